#include "pipeline/reference/surface_points.hpp"

#include "pipeline/frame/scene_geometry.hpp"
#include "pipeline/passes/surface_ids.hpp"
#include "pipeline/scene/camera.hpp"
#include "raster/device.hpp"

namespace pipeline {

SurfacePoints surfacePoints(const Scene& scene, int w, int h, int threads) {
  const SceneGeometry g = buildSceneGeometry(scene, w, h);
  raster::Device device({.threads = threads});
  raster::DepthStencilSurface ds(w, h, raster::DepthFormat::D24_UNORM_S8_UINT);
  ds.clear(1.0f, 0);
  raster::Framebuffer depth_fb;
  depth_fb.depth_stencil = &ds;
  drawDepthPrepass(device, depth_fb, g);
  const SurfaceIds ids = surfaceIds(device, depth_fb, g);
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
      sp.object[i] = ids.object[i];
      sp.triangle[i] = ids.triangle[i];
      if (ids.object[i] < 0) continue;
      sp.position[i] = unproject(inv, x + 0.5, y + 0.5, ds.depthAt(x, y), w, h);
    }
  }
  return sp;
}

}  // namespace pipeline
