#include "pipeline/passes/pass_states.hpp"

namespace pipeline {

raster::PipelineState additiveFacesPass(raster::CompareFunc depth_func, raster::CullMode cull) {
  raster::PipelineState s;
  s.rasterizer.cull = cull;
  s.rasterizer.depth_clamp = true;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = false;
  s.depth_stencil.depth_func = depth_func;
  s.blend[0] = raster::BlendState::additive();
  return s;
}

raster::PipelineState stencilMarkPass() {
  raster::PipelineState s;
  s.rasterizer.cull = raster::CullMode::Back;
  s.rasterizer.depth_clamp = true;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = false;
  s.depth_stencil.depth_func = raster::CompareFunc::Less;
  s.depth_stencil.stencil_test = true;
  s.depth_stencil.front.pass = raster::StencilOp::Replace;
  s.depth_stencil.front.ref = 1;
  s.depth_stencil.back = s.depth_stencil.front;
  s.color_write_mask[0] = 0;
  return s;
}

raster::PipelineState stencilMarkedShadePass() {
  raster::PipelineState s =
      additiveFacesPass(raster::CompareFunc::Greater, raster::CullMode::Front);
  s.depth_stencil.stencil_test = true;
  s.depth_stencil.front.func = raster::CompareFunc::Equal;
  s.depth_stencil.front.ref = 1;
  s.depth_stencil.front.pass = raster::StencilOp::Zero;
  s.depth_stencil.front.depth_fail = raster::StencilOp::Zero;
  s.depth_stencil.back = s.depth_stencil.front;
  return s;
}

raster::PipelineState stencilSelectPass(raster::CompareFunc func) {
  raster::PipelineState s;
  s.depth_stencil.stencil_test = true;
  s.depth_stencil.front.func = func;  // ref 0
  s.depth_stencil.back = s.depth_stencil.front;
  return s;
}

raster::PipelineState additiveColorPass() {
  raster::PipelineState s;
  s.blend[0] = raster::BlendState::additive();
  return s;
}

raster::PipelineState stencilVolumeCountingPass(bool zpass) {
  raster::PipelineState s;
  s.rasterizer.depth_clamp = true;  // nothing lost to the near or far plane
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = false;
  s.depth_stencil.depth_func = raster::CompareFunc::Less;
  s.depth_stencil.stencil_test = true;
  if (zpass) {
    s.depth_stencil.front.pass = raster::StencilOp::IncrWrap;
    s.depth_stencil.back.pass = raster::StencilOp::DecrWrap;
  } else {
    // A light cap coincides with the receiver it lies on: LESS fails there,
    // so the cap counts as behind the point, which z-fail needs.
    s.depth_stencil.front.depth_fail = raster::StencilOp::DecrWrap;
    s.depth_stencil.back.depth_fail = raster::StencilOp::IncrWrap;
  }
  s.color_write_mask[0] = 0;
  return s;
}

}  // namespace pipeline
