#include "pipeline/reference/surface_points.hpp"

#include <cstring>

#include "pipeline/frame/scene_geometry.hpp"
#include "pipeline/scene/camera.hpp"
#include "raster/device.hpp"
#include "shaders_cpp/basic.hpp"

namespace pipeline {

SurfacePoints surfacePoints(const Scene& scene, int w, int h, int threads) {
  const SceneGeometry g = buildSceneGeometry(scene, w, h);
  raster::Device device({.threads = threads});
  raster::DepthStencilSurface ds(w, h, raster::DepthFormat::D24_UNORM_S8_UINT);
  ds.clear(1.0f, 0);
  raster::ColorSurface ids(w, h, raster::ColorFormat::R32_UINT);
  ids.clearInteger(0);
  raster::ColorSurface triangles(w, h, raster::ColorFormat::R32_UINT);
  triangles.clearInteger(0);
  raster::Framebuffer depth_fb;
  depth_fb.depth_stencil = &ds;
  drawDepthPrepass(device, depth_fb, g);
  raster::PipelineState equal;
  equal.depth_stencil.depth_test = true;
  equal.depth_stencil.depth_func = raster::CompareFunc::Equal;
  raster::Framebuffer id_fb = depth_fb;
  id_fb.color[0] = &ids;
  id_fb.color[1] = &triangles;
  for (size_t i = 0; i < g.objects.size(); ++i) {
    device.draw(id_fb, equal, std::span<const glm::vec4>(g.objects[i].clip),
                std::span<const uint32_t>(g.objects[i].indices), shaders::ClipPositionVertex{},
                shaders::ObjectAndPrimitive{static_cast<int>(i) + 1});
  }
  SurfacePoints sp;
  sp.width = w;
  sp.height = h;
  sp.position.resize(static_cast<size_t>(w) * h);
  sp.object.resize(sp.position.size());
  sp.triangle.assign(sp.position.size(), -1);
  sp.depth_keys.assign(ds.depthKeys().begin(), ds.depthKeys().end());
  const Mat4 inv = inverse(g.view_projection);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      uint32_t id, triangle;
      std::memcpy(&id, ids.row(y) + 4 * x, 4);
      std::memcpy(&triangle, triangles.row(y) + 4 * x, 4);
      sp.object[i] = static_cast<int32_t>(id) - 1;
      if (id == 0) continue;
      sp.triangle[i] = static_cast<int32_t>(triangle);
      sp.position[i] = unproject(inv, x + 0.5, y + 0.5, ds.depthAt(x, y), w, h);
    }
  }
  return sp;
}

}  // namespace pipeline
