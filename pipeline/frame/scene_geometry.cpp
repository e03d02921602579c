#include "pipeline/frame/scene_geometry.hpp"

#include <glm/geometric.hpp>

#include "pipeline/scene/bunny_plane.hpp"
#include "shaders_cpp/basic.hpp"

namespace pipeline {
namespace {

constexpr double kCreaseCos = 0.766044443118978;  // cos 40 degrees

void buildObject(const SceneObject& obj, const Mat4& mvp, ObjectGeometry& g) {
  const TriangleMesh& m = obj.mesh;
  g.clip.reserve(m.positions.size());
  for (const glm::vec3& p : m.positions)
    g.clip.push_back(transformToClip(mvp, p));
  const std::vector<uint32_t> weld = weldByPosition(m);
  std::vector<glm::dvec3> face_normals(m.triangles.size());
  std::vector<glm::dvec3> smooth(m.positions.size(), glm::dvec3(0.0));
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    const auto& t = m.triangles[f];
    const glm::dvec3 a(m.positions[t[0]]), b(m.positions[t[1]]), c(m.positions[t[2]]);
    const glm::dvec3 n = glm::cross(b - a, c - a);  // area-weighted
    face_normals[f] = n;
    for (uint32_t v : t)
      smooth[weld[v]] += n;
    g.indices.insert(g.indices.end(), t.begin(), t.end());
  }
  g.corners.reserve(3 * m.triangles.size());
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    const double len = glm::length(face_normals[f]);
    const glm::dvec3 fn = len > 0.0 ? face_normals[f] / len : glm::dvec3(0.0, 1.0, 0.0);
    for (uint32_t v : m.triangles[f]) {
      const double sl = glm::length(smooth[weld[v]]);
      glm::dvec3 n = sl > 0.0 ? smooth[weld[v]] / sl : fn;
      if (glm::dot(n, fn) < kCreaseCos) n = fn;
      g.corners.push_back(
          {g.clip[v], m.positions[v], glm::vec3(n), m.uvs.empty() ? glm::vec2(0.0f) : m.uvs[v]});
    }
  }
  if (obj.casts) g.adjacency = buildEdgeAdjacency(m);
}

}  // namespace

SceneGeometry buildSceneGeometry(const Scene& scene, int width, int height) {
  return buildSceneGeometry(scene, width, height, viewProjection(scene.camera, width, height));
}

SceneGeometry buildSceneGeometry(const Scene& scene, int width, int height,
                                 const Mat4& view_projection) {
  SceneGeometry g;
  g.width = width;
  g.height = height;
  g.view_projection = view_projection;
  g.objects.resize(scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i)
    buildObject(scene.objects[i], g.view_projection, g.objects[i]);
  for (size_t i = 0; i < scene.objects.size(); ++i)
    g.objects[i].name = scene.objects[i].name;
  return g;
}

void drawDepthPrepass(raster::Device& device, const raster::Framebuffer& fb,
                      const SceneGeometry& geometry) {
  const raster::PipelineState prepass = depthPrepassState(false);
  for (const ObjectGeometry& o : geometry.objects) {
    device.labelDraws(o.name);
    device.draw(fb, prepass, std::span<const glm::vec4>(o.clip),
                std::span<const uint32_t>(o.indices), shaders::ClipPositionVertex{},
                raster::NullFragment{});
  }
  device.labelDraws("");
}

}  // namespace pipeline
