#include "pipeline/passes/surface_ids.hpp"

#include <cstring>

#include <glm/geometric.hpp>

#include "pipeline/scene/camera.hpp"
#include "shaders_cpp/basic.hpp"

namespace pipeline {

SurfaceIds surfaceIds(raster::Device& device, const raster::Framebuffer& depth_fb,
                      const SceneGeometry& g) {
  const int w = depth_fb.depth_stencil->width(), h = depth_fb.depth_stencil->height();
  raster::ColorSurface ids(w, h, raster::ColorFormat::R32_UINT);
  ids.clearInteger(0);
  raster::ColorSurface triangles(w, h, raster::ColorFormat::R32_UINT);
  triangles.clearInteger(0);
  raster::PipelineState equal;
  equal.depth_stencil.depth_test = true;
  equal.depth_stencil.depth_func = raster::CompareFunc::Equal;
  raster::Framebuffer fb = depth_fb;
  fb.color[0] = &ids;
  fb.color[1] = &triangles;
  for (size_t i = 0; i < g.objects.size(); ++i) {
    device.labelDraws(g.objects[i].name);
    device.draw(fb, equal, std::span<const glm::vec4>(g.objects[i].clip),
                std::span<const uint32_t>(g.objects[i].indices), shaders::ClipPositionVertex{},
                shaders::ObjectAndPrimitive{static_cast<int>(i) + 1});
  }
  device.labelDraws("");
  SurfaceIds s;
  s.width = w;
  s.height = h;
  s.object.assign(static_cast<size_t>(w) * h, -1);
  s.triangle.assign(s.object.size(), -1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      uint32_t id, triangle;
      std::memcpy(&id, ids.row(y) + 4 * x, 4);
      std::memcpy(&triangle, triangles.row(y) + 4 * x, 4);
      if (id == 0) continue;
      const size_t i = static_cast<size_t>(y) * w + x;
      s.object[i] = static_cast<int32_t>(id) - 1;
      s.triangle[i] = static_cast<int32_t>(triangle);
    }
  }
  return s;
}

glm::dvec3 exactSurfacePoint(const Mat4& inverse_vp, int width, int height, int x, int y,
                             const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::dvec3 near = unproject(inverse_vp, x + 0.5, y + 0.5, 0.0, width, height);
  const glm::dvec3 far = unproject(inverse_vp, x + 0.5, y + 0.5, 1.0, width, height);
  const glm::dvec3 da(a), n = glm::cross(glm::dvec3(b) - da, glm::dvec3(c) - da);
  const glm::dvec3 d = far - near;
  const double denom = glm::dot(n, d);
  if (denom == 0.0) return unproject(inverse_vp, x + 0.5, y + 0.5, 0.5, width, height);
  return near + (glm::dot(n, da - near) / denom) * d;
}

std::optional<glm::dvec3> exactReceiverPoint(const Scene& scene, const SurfaceIds& ids,
                                             const Mat4& inverse_vp, int x, int y) {
  const size_t i = static_cast<size_t>(y) * ids.width + x;
  if (ids.object[i] < 0) return std::nullopt;
  const SceneObject& obj = scene.objects[static_cast<size_t>(ids.object[i])];
  if (!obj.receives) return std::nullopt;
  const auto& t = obj.mesh.triangles[static_cast<size_t>(ids.triangle[i])];
  return exactSurfacePoint(inverse_vp, ids.width, ids.height, x, y, obj.mesh.positions[t[0]],
                           obj.mesh.positions[t[1]], obj.mesh.positions[t[2]]);
}

}  // namespace pipeline
