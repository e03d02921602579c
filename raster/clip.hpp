// Homogeneous clipping of one triangle in clip space (before the divide).
// Planes: near and far (unless depth clamp), the four guard-band sides and
// w > 0, so vertices at infinity (w = 0) and triangles crossing the eye plane
// come out as finite window-space polygons. A vertex is a run of floats
// [x, y, z, w, varying...]; varyings are interpolated linearly in clip space,
// which is what makes the later perspective-correct interpolation right.
#pragma once

#include <cstdint>

#include "raster/limits.hpp"
#include "raster/state.hpp"

namespace raster {

struct ClipPlanes {
  // Guard band in NDC: x in [x_min, x_max], y in [y_min, y_max].
  float x_min, x_max, y_min, y_max;
  ClipDepth clip_depth;
  bool depth_clamp;  // no near/far planes
};

// Bit p is set when the vertex is outside plane p (distance < 0).
uint32_t clipOutcode(const float* vertex, const ClipPlanes& planes);

// Clips the triangle against every plane its vertices' outcodes name.
// Writes at most kMaxClippedVertices vertices of `stride` floats to `out`
// and returns their count (0 when nothing is left, otherwise >= 3). The
// intersection on an edge is always computed from its inside end towards its
// outside end, so two triangles sharing an edge produce identical points.
int clipTriangle(const float* const in[3], uint32_t planes_mask, int stride,
                 const ClipPlanes& planes, float* out);

}  // namespace raster
