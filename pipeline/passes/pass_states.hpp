// The pipeline-state recipes the techniques' passes are made of, named once:
// faces that add into a colour target against the camera's depth, the
// two-pass stencil culling of wedge halves, full-screen passes selected by
// the stencil, additive receiver passes, and the two-sided stencil counting
// of shadow volumes. Each returns a plain PipelineState a pass may adjust.
#pragma once

#include "raster/state.hpp"

namespace pipeline {

// Faces of a volume or wedge adding into colour target 0: tested against the
// camera's depth with `depth_func`, no depth write, depth clamp on (nothing
// lost to the near or far plane), `cull` as given.
raster::PipelineState additiveFacesPass(raster::CompareFunc depth_func, raster::CullMode cull);

// The two-pass stencil culling of a convex solid (ssv03's wedge halves):
// its front faces in front of the receiver set stencil 1 and write no
// colour; its back faces behind the receiver shade additively where the
// stencil is 1 and clear it, so only receivers inside the solid are shaded.
raster::PipelineState stencilMarkPass();
raster::PipelineState stencilMarkedShadePass();

// A full-screen pass that writes where the stencil value compares `func`
// against 0 (NotEqual: in a shadow volume; Equal: lit).
raster::PipelineState stencilSelectPass(raster::CompareFunc func);

// Additive blending into colour target 0, nothing else (a receiver pass
// that sums into an accumulation target).
raster::PipelineState additiveColorPass();

// Shadow-volume faces counted into the stencil, both sides at once: z-pass
// (INCR_WRAP front / DECR_WRAP back where the depth test passes) or z-fail
// (INCR_WRAP back / DECR_WRAP front where it fails); no colour, no depth write.
raster::PipelineState stencilVolumeCountingPass(bool zpass);

}  // namespace pipeline
