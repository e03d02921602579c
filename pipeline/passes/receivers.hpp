// The receiver pass: every receiving object drawn with depth EQUAL against
// the camera's depth, so a per-receiver program runs on each pixel the
// prepass kept: once, except where two receiver triangles tie in depth
// there (a sliver's faces within one D24 step), where both pass. A pass
// that writes does not mind; one that adds must let one through (accum's
// stencil mark). Every technique that writes V per receiver uses it.
#pragma once

#include "pipeline/frame/technique.hpp"
#include "shaders_cpp/lighting.hpp"

namespace pipeline {

// Draws every receiving object with depth EQUAL against the camera's depth
// (added to `state`) and `fs` writing into `target`, in one batch: the
// objects' tiles run in one parallel region, each tile's draws in order (the
// bytes of drawing them one by one), and tiles_touched counts the pass's
// tiles once, as every batched pass does (a tile two receivers cover, once).
template <class FS>
void drawReceivers(VisibilityPass& pass, raster::ColorSurface& target, raster::PipelineState equal,
                   const FS& fs) {
  equal.depth_stencil.depth_test = true;
  equal.depth_stencil.depth_func = raster::CompareFunc::Equal;
  raster::Framebuffer fb = pass.framebuffer;
  fb.color[0] = &target;
  raster::BatchScope batch(pass.device);
  for (size_t o = 0; o < pass.scene.objects.size(); ++o) {
    if (!pass.scene.objects[o].receives) continue;
    const auto& corners = pass.geometry.objects[o].corners;
    pass.device.labelDraws(pass.scene.objects[o].name);
    pass.device.draw(fb, equal, std::span<const shaders::LitVertex>(corners),
                     shaders::LitVertexProgram{}, fs);
  }
  pass.device.labelDraws("");
  pass.log.add(batch.submit());
}

}  // namespace pipeline
