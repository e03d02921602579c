// The contract between a draw's set-up and its tile workers: plain data,
// derived once per draw from the pipeline state, the framebuffer and the
// fragment program's traits. Also the per-sample arithmetic both sides share
// (depth and varying interpolation), so tests can call exactly what the
// rasterizer calls.
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/depth_stencil.hpp"
#include "raster/fragment.hpp"
#include "raster/limits.hpp"
#include "raster/setup_triangle.hpp"
#include "raster/state.hpp"
#include "raster/surface.hpp"

namespace raster {

class TileBins;

struct DrawContext {
  const SetupTriangle* triangles = nullptr;
  const float* varyings = nullptr;
  const TileBins* bins = nullptr;

  ColorSurface* color[kMaxColorTargets] = {};
  uint8_t color_mask[kMaxColorTargets] = {};
  DepthStencilSurface* depth_stencil = nullptr;
  DepthFormat depth_format = DepthFormat::D24_UNORM_S8_UINT;

  bool depth_test = false, depth_write = false;
  CompareFunc depth_func = CompareFunc::Always;
  bool stencil_test = false;
  StencilFaceState stencil_face[2] = {};  // [0] back, [1] front
  bool depth_bounds_test = false;
  uint32_t depth_bounds_min_key = 0, depth_bounds_max_key = 0;
  bool scissor = false;
  int scissor_x0 = 0, scissor_y0 = 0, scissor_x1 = 0, scissor_y1 = 0;  // [x0, x1)
  float min_depth = 0.0f, max_depth = 1.0f;

  bool early_tests = true;   // depth/stencil before the fragment program
  bool hiz_reject[2] = {};   // whole-block depth rejection is invisible, per face
};

// Window depth of the sample with unbiased edge values e1, e2 (docs/precision.md,
// "Depth interpolation"): z0 + b1 dz1 + b2 dz2 in double with b_k = e_k / area2,
// rounded to float, clamped to the triangle's vertex range, biased, and clamped
// to the depth range.
inline float interpolateDepth(const SetupTriangle& t, int64_t e1, int64_t e2, float min_depth,
                              float max_depth) {
  const double b1 = static_cast<double>(e1) * t.inv_area2;
  const double b2 = static_cast<double>(e2) * t.inv_area2;
  float z = static_cast<float>(t.z0 + b1 * t.dz1 + b2 * t.dz2);
  z = std::clamp(z, t.zmin, t.zmax);
  if (t.bias != 0.0f) z = z + t.bias;
  return clampDepth(z, min_depth, max_depth);
}

// Perspective-correct varyings (docs/precision.md, "Varyings"): with screen
// barycentrics b_k and q_k = 1/w_k, p_k = b_k q_k / sum(b q) in double, rounded
// to float; varying = a0 + p1 (a1 - a0) + p2 (a2 - a0) in float.
template <int N>
inline void interpolateVaryings(const SetupTriangle& t, const float* arena, int64_t e0, int64_t e1,
                                int64_t e2, std::array<float, N>& out) {
  const double w0 = static_cast<double>(e0) * t.inv_area2 * t.inv_w[0];
  const double w1 = static_cast<double>(e1) * t.inv_area2 * t.inv_w[1];
  const double w2 = static_cast<double>(e2) * t.inv_area2 * t.inv_w[2];
  const double sum = w0 + w1 + w2;
  const float p1 = static_cast<float>(w1 / sum), p2 = static_cast<float>(w2 / sum);
  const float* a0 = arena + t.varyings;
  const float* d1 = a0 + N;
  const float* d2 = a0 + 2 * N;
  for (int i = 0; i < N; ++i) out[i] = a0[i] + p1 * d1[i] + p2 * d2[i];
}

// FLOAT -> UNORM8 for the plain RGBA8 colour path: clamp to [0, 1] (NaN -> 0),
// then v * 255 + 0.5 in float and truncate (D3D11 3.2.3.6).
inline uint8_t unorm8FromFloat(float v) {
  if (!(v > 0.0f)) return 0;
  if (v >= 1.0f) return 255;
  return static_cast<uint8_t>(v * 255.0f + 0.5f);
}

}  // namespace raster
