#include "pipeline/techniques/flood04/flood_frame.hpp"

namespace pipeline {

Mat4 enlargedViewProjection(const Mat4& view_projection, int width, int height, int margin) {
  Mat4 m = view_projection;
  const double sx = static_cast<double>(width) / (width + 2 * margin);
  const double sy = static_cast<double>(height) / (height + 2 * margin);
  for (int c = 0; c < 4; ++c) {  // column-major: rows 0 and 1 are clip x and y
    m[c * 4 + 0] *= sx;
    m[c * 4 + 1] *= sy;
  }
  return m;
}

FloodFrame enlargedFrame(VisibilityPass& pass, int margin) {
  FloodFrame f;
  f.margin = margin;
  f.width = pass.geometry.width + 2 * margin;
  f.height = pass.geometry.height + 2 * margin;
  if (margin == 0) {
    f.geometry = &pass.geometry;
    f.depth = pass.framebuffer;
    return f;
  }
  PassScope prepass(pass.log, "enlarged depth prepass");
  f.own_geometry = std::make_unique<SceneGeometry>(
      buildSceneGeometry(pass.scene, f.width, f.height,
                         enlargedViewProjection(pass.geometry.view_projection, pass.geometry.width,
                                                pass.geometry.height, margin)));
  f.geometry = f.own_geometry.get();
  f.own_depth = std::make_unique<raster::DepthStencilSurface>(
      f.width, f.height, raster::DepthFormat::D24_UNORM_S8_UINT);
  f.own_depth->clear(1.0f, 0);
  f.depth.depth_stencil = f.own_depth.get();
  {
    raster::BatchScope batch(pass.device);
    drawDepthPrepass(pass.device, f.depth, *f.geometry);
    pass.log.add(batch.submit());
  }
  pass.log.noteBuffer("enlarged depth", *f.own_depth);
  prepass.end({{"depth", nullptr, f.own_depth.get()}});
  return f;
}

}  // namespace pipeline
