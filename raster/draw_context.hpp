// The contract between a draw's set-up and its tile workers: plain data,
// derived once per draw from the pipeline state, the framebuffer and the
// fragment program's traits. Also the per-sample arithmetic both sides share
// (depth and varying interpolation), so tests can call exactly what the
// rasterizer calls.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "raster/blend_target.hpp"
#include "raster/depth_stencil.hpp"
#include "raster/fragment.hpp"
#include "raster/fragment_lanes.hpp"
#include "raster/limits.hpp"
#include "raster/pixel_trace.hpp"
#include "raster/setup_triangle.hpp"
#include "raster/simd.hpp"
#include "raster/state.hpp"
#include "raster/surface.hpp"

namespace raster {

class TileBins;

struct DrawContext {
  const SetupTriangle* triangles = nullptr;
  const float* varyings = nullptr;
  const TileBins* bins = nullptr;

  TargetContext target[kMaxColorTargets] = {};
  const PrecisionModel* model = nullptr;
  bool integer_targets = false;  // any bound target is R16_SINT or R32_UINT (stage icolor)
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

  bool early_tests = true;  // depth/stencil before the fragment program
  bool hiz_reject[2] = {};  // whole-block depth rejection is invisible, per face

  // Stencil ops of the depth-pass and depth-fail cases as ((s & a) ^ x) + d
  // (mod 256), for faces whose stencil func is Always and whose two ops are
  // of that form (Keep, Zero, Replace, Invert, IncrWrap, DecrWrap): then a
  // NullFragment draw takes the vectorized block path.
  struct AffineStencilOp {
    uint8_t a = 0xff, x = 0, d = 0;
  };
  bool block_path[2] = {};
  AffineStencilOp stencil_pass_op[2], stencil_zfail_op[2];
  // Early tests that write nothing to the stencil (its ops Keep or its write
  // mask 0) and no depth bounds: a full block's tests run at once, before any
  // sample is shaded (depth_stencil_block.hpp), per face.
  bool quiet_tests[2] = {};

  PixelTrace* trace = nullptr;  // the device's pixel history, if any
  int draw_index = 0;           // this draw's number on its device
};

// Window depth of the sample with unbiased edge values e1, e2 (docs/precision.md,
// "Depth interpolation"): z0 + b1 dz1 + b2 dz2 in double with b_k = e_k fl(1 / area2),
// rounded to float, clamped to the triangle's vertex range, biased, and clamped
// to the depth range.
inline float interpolateDepth(const SetupTriangle& t, int64_t e1, int64_t e2, float min_depth,
                              float max_depth) {
  const double b1 = static_cast<double>(e1) * t.inv_area2;
  const double b2 = static_cast<double>(e2) * t.inv_area2;
  float z = static_cast<float>(t.z0 + b1 * t.dz1 + b2 * t.dz2);
  z = std::clamp(z, t.zmin, t.zmax);
  z = z + t.bias;  // also when 0: -0 + 0 = +0, which the clamp below would give anyway
  return clampDepth(z, min_depth, max_depth);
}

// The same rule for the samples of one 8x8 block, written so the compiler can
// vectorize it: e_k at sample (i, j) is e_k(origin) + i sx_k + j sy_k, an
// integer below 2^50, so forming it as a sum of doubles is exact and the
// result is bit-identical to interpolateDepth (tests/raster/depth_test.cpp
// compares the two). The double sum runs four lanes at a time, the clamps and
// the D24 conversion eight (depth24FromFloat's float form). A triangle of
// constant depth (dz1 = dz2 = 0, z0 != 0) has z0 + (+-0) + (+-0) = z0 at
// every sample, so one row serves the block. Fills z and the depth keys,
// each where it is non-null, for the rows whose bit is set in row_mask.
inline void interpolateBlockDepth(const SetupTriangle& t, int64_t e1_origin, int64_t e2_origin,
                                  int64_t sx1, int64_t sy1, int64_t sx2, int64_t sy2,
                                  unsigned row_mask, float min_depth, float max_depth,
                                  DepthFormat format, float* z, uint32_t* keys) {
  using namespace simd;
  if (z == nullptr && keys == nullptr) return;
  const f8 zmin = splat<f8>(t.zmin), zmax = splat<f8>(t.zmax), bias = splat<f8>(t.bias);
  const f8 lo = splat<f8>(min_depth + 0.0f), hi = splat<f8>(max_depth);
  const bool d24 = format == DepthFormat::D24_UNORM_S8_UINT;
  struct Row {
    f8 z;
    u8 keys;
  };
  auto finish = [&](f8 v) {
    v = maxOf(zmin, v);
    v = minOf(v, zmax);
    v = v + bias;
    v = maxOf(v, lo);  // as clampDepth: -0 -> +0
    v = minOf(v, hi);
    return Row{v, d24 ? depth24FromFloat(v) : reinterpret_cast<u8>(v)};
  };
  auto storeRow = [&](const Row& r, int j) {
    if (z != nullptr) store(z + 8 * j, r.z);
    if (keys != nullptr) store(keys + 8 * j, r.keys);
  };
  if (t.dz1 == 0.0 && t.dz2 == 0.0 && t.z0 != 0.0) {
    const Row r = finish(splat<f8>(static_cast<float>(t.z0)));
    for (int j = 0; j < 8; ++j)
      if (row_mask & (1u << j)) storeRow(r, j);
    return;
  }
  const d4 lane = {0.0, 1.0, 2.0, 3.0};
  // i * s_k for lanes i = 0..3 and 4..7, exact (integers below 2^50).
  const d4 dx1[2] = {lane * static_cast<double>(sx1), (lane + 4.0) * static_cast<double>(sx1)};
  const d4 dx2[2] = {lane * static_cast<double>(sx2), (lane + 4.0) * static_cast<double>(sx2)};
  const double inv = t.inv_area2, z0 = t.z0, dz1 = t.dz1, dz2 = t.dz2;
  for (int j = 0; j < 8; ++j) {
    if (!(row_mask & (1u << j))) continue;
    const double r1 = static_cast<double>(e1_origin + sy1 * j);
    const double r2 = static_cast<double>(e2_origin + sy2 * j);
    f4 half[2];
    for (int h = 0; h < 2; ++h) {
      const d4 b1 = (r1 + dx1[h]) * inv;
      const d4 b2 = (r2 + dx2[h]) * inv;
      half[h] = __builtin_convertvector(z0 + b1 * dz1 + b2 * dz2, f4);
    }
    storeRow(finish(join(half[0], half[1])), j);
  }
}

// Perspective-correct varyings (docs/precision.md, "Varyings"): with screen
// barycentrics b_k = e_k fl(1 / area2) and q_k = 1/w_k, p_k = b_k q_k / sum(b q)
// in double, rounded to float; varying = a0 + p1 (a1 - a0) + p2 (a2 - a0) in float.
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
  for (int i = 0; i < N; ++i)
    out[i] = a0[i] + p1 * d1[i] + p2 * d2[i];
}

// The same rule for the eight samples of a block row, lane i at edge values
// e_k = e_row_k + i sx_k: integers below 2^50, so forming them as sums of
// doubles is exact, and every lane makes interpolateVaryings' operations in
// its order (FragmentLanes.RowFormGivesTheSampleFormsBitsThroughWholeDraws).
template <int N>
inline void interpolateRowVaryings(const SetupTriangle& t, const float* arena,
                                   const int64_t (&e_row)[3], const int64_t (&sx)[3],
                                   std::array<simd::f8, N>& out) {
  using namespace simd;
  // In two halves of four lanes: GCC builds an eight-double vector's scalar
  // operands through memory, which stalled the row on store forwarding.
  const d4 lane[2] = {{0.0, 1.0, 2.0, 3.0}, {4.0, 5.0, 6.0, 7.0}};
  f4 p[2][2];  // [k - 1][half]
  for (int h = 0; h < 2; ++h) {
    d4 w[3];
    for (int k = 0; k < 3; ++k) {
      const d4 e = static_cast<double>(e_row[k]) + lane[h] * static_cast<double>(sx[k]);
      w[k] = e * t.inv_area2 * t.inv_w[k];
    }
    const d4 sum = w[0] + w[1] + w[2];
    p[0][h] = __builtin_convertvector(w[1] / sum, f4);
    p[1][h] = __builtin_convertvector(w[2] / sum, f4);
  }
  const f8 p1 = __builtin_shufflevector(p[0][0], p[0][1], 0, 1, 2, 3, 4, 5, 6, 7);
  const f8 p2 = __builtin_shufflevector(p[1][0], p[1][1], 0, 1, 2, 3, 4, 5, 6, 7);
  const float* a0 = arena + t.varyings;
  const float* d1 = a0 + N;
  const float* d2 = a0 + 2 * N;
  for (int i = 0; i < N; ++i)
    out[i] = splat<f8>(a0[i]) + p1 * d1[i] + p2 * d2[i];
}

}  // namespace raster
