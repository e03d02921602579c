// flood04's enlarged image (Arvo et al. 2004, section 3.2): the camera's
// frustum widened by `margin` pixels on every side at the same pixel
// density, so hard-shadow boundaries just outside the image still spread
// into it. Clip x and y are scaled by w / (w + 2m) and h / (h + 2m), which
// puts pixel (x, y) of the frame at (x + m, y + m) of the enlarged image;
// its own depth prepass draws the scene there. A margin of 0 is the frame
// itself (the pass's geometry and prepass depth).
#pragma once

#include <memory>

#include "pipeline/frame/technique.hpp"

namespace pipeline {

struct FloodFrame {
  int width = 0, height = 0, margin = 0;
  const SceneGeometry* geometry = nullptr;
  raster::Framebuffer depth;  // the enlarged image's prepass depth
  std::unique_ptr<SceneGeometry> own_geometry;
  std::unique_ptr<raster::DepthStencilSurface> own_depth;
};

// The camera's view-projection for a width x height image widened by
// `margin` pixels on every side (clip x, y scaled).
Mat4 enlargedViewProjection(const Mat4& view_projection, int width, int height, int margin);

// Draws the enlarged prepass (logged as its own pass) when margin > 0.
FloodFrame enlargedFrame(VisibilityPass& pass, int margin);

}  // namespace pipeline
