// Triangle setup: from clipped clip-space vertices to the plain data the tile
// rasterizer consumes. Perspective divide and viewport transform, snapping to
// 16.8 fixed point, facing and culling from the snapped winding, integer edge
// functions with the top-left fill rule, the depth plane and its bias, and the
// per-vertex data of perspective-correct interpolation (docs/precision.md).
#pragma once

#include <cstdint>

#include "raster/depth_stencil.hpp"
#include "raster/fixed_point.hpp"
#include "raster/plane_memory.hpp"
#include "raster/state.hpp"

namespace raster {

// E(px, py) = a px + b py + c over fixed-point sample positions; the sample is
// inside the edge when E + bias >= 0, bias = 0 on top and left edges, -1 on the
// others (D3D11 3.4.2.1 top-left rule). Unbiased E / area2 is a barycentric.
struct EdgeFunction {
  int64_t a, b, c;
  int64_t bias;
};

struct SetupTriangle {
  EdgeFunction edge[3];            // edge k is opposite vertex k
  int min_x, min_y, max_x, max_y;  // inclusive pixel bounds, clipped to the render area
  double inv_area2;                // 1 / (twice the area, in fixed units squared)
  double z0, dz1, dz2;             // window depth at vertex 0, and z1 - z0, z2 - z0 (exact)
  float zmin, zmax;                // vertex depth range, before bias
  float bias;                      // D3D11 depth bias of this triangle
  float inv_w[3];                  // 1 / w_clip per vertex
  uint32_t varyings;               // offset in the draw's varying arena (a0[N], a1-a0[N], a2-a0[N])
  bool front_facing;
  uint32_t primitive;  // index of the input triangle in its draw (pixel history)
};

// Viewport, depth range and render area of one draw, derived once.
struct WindowTransform {
  float sx, tx, sy, ty, sz, tz;  // window = ndc * s + t  (sy < 0: +y down)
  float min_depth, max_depth;
  int area_x0, area_y0, area_x1, area_y1;  // render area: viewport ∩ surface, [x0, x1)
  DepthFormat depth_format;
  bool has_depth;
  CullMode cull;
  FrontFace front_face;
  int32_t depth_bias;
  float slope_scaled_depth_bias, depth_bias_clamp;
};

struct WindowVertex {
  int64_t x, y;  // 16.8 fixed point
  float z;       // window depth, before bias
  float inv_w;
  const float* varyings;
};

// Divide, viewport transform and snap of one clip-space vertex [x, y, z, w, ...].
// Inline: called out of line, its result came back through memory that the
// primitive stage's 16-byte loads could not forward from (bench/README.md,
// session 24).
inline WindowVertex toWindow(const float* clip, const WindowTransform& t) {
  const float w = clip[3];
  const float nx = clip[0] / w, ny = clip[1] / w, nz = clip[2] / w;
  WindowVertex v;
  v.x = snapToFixed(nx * t.sx + t.tx);
  v.y = snapToFixed(ny * t.sy + t.ty);
  v.z = nz * t.sz + t.tz;
  v.inv_w = 1.0f / w;
  v.varyings = clip + 4;
  return v;
}

// Twice the signed area of the snapped triangle, in window coordinates (y down):
// > 0 is clockwise as seen on screen, and so clockwise in NDC too.
int64_t signedArea2(const WindowVertex& v0, const WindowVertex& v1, const WindowVertex& v2);

enum class SetupResult { Ok, Degenerate, Empty };

// Facing comes from the (clipped) polygon's winding: polygon_positive is the
// sign of its area. A fan triangle of the other sign is a rounding sliver and,
// like a zero-area one, counts as degenerate.
SetupResult setupTriangle(const WindowVertex (&v)[3], bool polygon_positive, bool front_facing,
                          int varying_count, const WindowTransform& t, Plane<float>& varying_arena,
                          SetupTriangle& out);

}  // namespace raster
