#include "pipeline/scene/bunny_plane.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/scene/data_dir.hpp"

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

namespace {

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

ClipMesh toClip(const TriangleMesh& m, const Mat4& mvp, std::vector<glm::vec4> colors) {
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
  scene.bunny_world = loadMesh(dir + "/bunny.drc");  // normalised by the generator
  scene.ground_world = loadMesh(dir + "/plane.drc");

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
