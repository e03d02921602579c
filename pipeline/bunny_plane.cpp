#include "pipeline/bunny_plane.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "pipeline/deterministic_math.hpp"

#ifndef PENUMBRA_SOURCE_DATA_DIR
#error "PENUMBRA_SOURCE_DATA_DIR must be defined by the build"
#endif

namespace pipeline {

raster::PipelineState depthPrepassState(bool color_writes) {
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = true;
  s.depth_stencil.depth_func = raster::CompareFunc::Less;
  if (!color_writes) s.color_write_mask[0] = 0;
  return s;
}

raster::PipelineState zpassShadowVolumeState(bool color_writes) {
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_func = raster::CompareFunc::Less;
  s.depth_stencil.stencil_test = true;
  s.depth_stencil.front.pass = raster::StencilOp::IncrWrap;
  s.depth_stencil.back.pass = raster::StencilOp::DecrWrap;
  if (!color_writes) s.color_write_mask[0] = 0;
  return s;
}

std::string meshDirectory() {
  if (const char* env = std::getenv("PENUMBRA_DATA_DIR")) return std::string(env) + "/meshes";
  return std::string(PENUMBRA_SOURCE_DATA_DIR) + "/meshes";
}

std::array<double, 16> lookAt(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up) {
  const glm::dvec3 f = glm::normalize(target - eye);
  const glm::dvec3 s = glm::normalize(glm::cross(f, up));
  const glm::dvec3 u = glm::cross(s, f);
  return {s.x,
          u.x,
          -f.x,
          0,
          s.y,
          u.y,
          -f.y,
          0,
          s.z,
          u.z,
          -f.z,
          0,
          -glm::dot(s, eye),
          -glm::dot(u, eye),
          glm::dot(f, eye),
          1};
}

std::array<double, 16> perspective(double fovy_degrees, double aspect, double n, double f) {
  const double cot = 1.0 / deterministicTan(fovy_degrees * kPi / 360.0);
  std::array<double, 16> m{};
  m[0] = cot / aspect;
  m[5] = cot;
  m[10] = (f + n) / (n - f);
  m[11] = -1.0;
  m[14] = 2.0 * f * n / (n - f);
  return m;
}

std::array<double, 16> multiply(const std::array<double, 16>& a, const std::array<double, 16>& b) {
  std::array<double, 16> r{};
  for (int c = 0; c < 4; ++c) {
    for (int row = 0; row < 4; ++row) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k)
        sum += a[k * 4 + row] * b[c * 4 + k];
      r[c * 4 + row] = sum;
    }
  }
  return r;
}

glm::vec4 transformToClip(const std::array<double, 16>& m, const glm::vec3& p) {
  double out[4];
  for (int row = 0; row < 4; ++row) {
    out[row] = m[row] * p.x + m[4 + row] * p.y + m[8 + row] * p.z + m[12 + row];
  }
  return {static_cast<float>(out[0]), static_cast<float>(out[1]), static_cast<float>(out[2]),
          static_cast<float>(out[3])};
}

namespace {

TriangleMesh normalizeBunny(TriangleMesh mesh) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const glm::vec3& p : mesh.positions) {
    lo = glm::min(lo, glm::dvec3(p));
    hi = glm::max(hi, glm::dvec3(p));
  }
  const double s = 1.0 / (hi.y - lo.y);
  const glm::dvec3 t(-s * (lo.x + hi.x) / 2.0, -s * lo.y, -s * (lo.z + hi.z) / 2.0);
  for (glm::vec3& p : mesh.positions)
    p = glm::vec3(s * glm::dvec3(p) + t);
  return mesh;
}

// Demo shading only (not a result of any technique): ambient + Lambert from Lc.
std::vector<glm::vec4> vertexColors(const TriangleMesh& m, glm::dvec3 light, glm::dvec3 albedo) {
  std::vector<glm::dvec3> normals(m.positions.size(), glm::dvec3(0.0));
  for (const auto& t : m.triangles) {
    const glm::dvec3 a(m.positions[t[0]]), b(m.positions[t[1]]), c(m.positions[t[2]]);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    for (uint32_t v : t)
      normals[v] += n;
  }
  std::vector<glm::vec4> colors;
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 n = glm::normalize(normals[i]);
    const glm::dvec3 l = glm::normalize(light - glm::dvec3(m.positions[i]));
    const double lambert = std::max(0.0, glm::dot(n, l));
    colors.emplace_back(glm::vec3(albedo * (0.15 + 0.85 * lambert)), 1.0f);
  }
  return colors;
}

ClipMesh toClip(const TriangleMesh& m, const std::array<double, 16>& mvp,
                std::vector<glm::vec4> colors) {
  ClipMesh c;
  for (const glm::vec3& p : m.positions)
    c.clip.push_back(transformToClip(mvp, p));
  c.color = std::move(colors);
  for (const auto& t : m.triangles)
    c.indices.insert(c.indices.end(), t.begin(), t.end());
  return c;
}

}  // namespace

BunnyPlaneScene makeBunnyPlane(int width, int height) {
  BunnyPlaneScene scene;
  scene.width = width;
  scene.height = height;
  const std::string dir = meshDirectory();
  scene.bunny_world = normalizeBunny(readObj(dir + "/bunny.obj"));
  scene.ground_world = readObj(dir + "/plane.obj");

  const auto view = lookAt({0.0, 1.5, 3.5}, {0.0, 0.4, 0.0}, {0.0, 1.0, 0.0});
  const auto proj = perspective(45.0, static_cast<double>(width) / height, 0.1, 100.0);
  const auto mvp = multiply(proj, view);
  const glm::dvec3 lc = scene.light_center;
  scene.bunny =
      toClip(scene.bunny_world, mvp, vertexColors(scene.bunny_world, lc, {0.9, 0.85, 0.8}));
  scene.ground =
      toClip(scene.ground_world, mvp, vertexColors(scene.ground_world, lc, {0.6, 0.65, 0.7}));

  // Silhouette edges w.r.t. Lc (SCENE.md pass B): edge -> its two triangles.
  const TriangleMesh& m = scene.bunny_world;
  std::vector<bool> lit(m.triangles.size());
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    const glm::dvec3 a(m.positions[m.triangles[i][0]]), b(m.positions[m.triangles[i][1]]),
        c(m.positions[m.triangles[i][2]]);
    lit[i] = glm::dot(glm::cross(b - a, c - a), lc - a) > 0.0;
  }
  std::map<std::pair<uint32_t, uint32_t>, std::vector<size_t>> edge_faces;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = m.triangles[i][k], b = m.triangles[i][(k + 1) % 3];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(i);
    }
  }
  TriangleMesh quads;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    if (!lit[i]) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = m.triangles[i][k], b = m.triangles[i][(k + 1) % 3];
      const auto& faces = edge_faces.at({std::min(a, b), std::max(a, b)});
      if (faces.size() != 2)
        throw std::runtime_error("bunny.obj: edge not shared by two triangles");
      const size_t other = faces[0] == i ? faces[1] : faces[0];
      if (lit[other]) continue;
      auto extrude = [&](uint32_t v) {
        const glm::dvec3 p(m.positions[v]);
        return glm::vec3(p + 1000.0 * glm::normalize(p - lc));
      };
      const uint32_t base = static_cast<uint32_t>(quads.positions.size());
      quads.positions.push_back(m.positions[b]);
      quads.positions.push_back(m.positions[a]);
      quads.positions.push_back(extrude(a));
      quads.positions.push_back(extrude(b));
      quads.triangles.push_back({base, base + 1, base + 2});
      quads.triangles.push_back({base, base + 2, base + 3});
      ++scene.silhouette_edges;
    }
  }
  scene.shadow_quads =
      toClip(quads, mvp, std::vector<glm::vec4>(quads.positions.size(), glm::vec4(1.0f)));
  return scene;
}

}  // namespace pipeline
