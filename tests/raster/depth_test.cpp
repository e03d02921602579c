// Depth: conversion to D24 and D32F, compare functions, depth range, clamp,
// bias (D3D11 15.10) and the depth-bounds test, by hand-computed values
// (docs/precision.md, "Depth").
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <utility>
#include <vector>

#include "raster/depth_stencil.hpp"
#include "raster/fixed_point.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using testing_support::Target;

TEST(Depth24, ConversionEdges) {
  EXPECT_EQ(raster::depth24FromFloat(0.0f), 0u);
  EXPECT_EQ(raster::depth24FromFloat(1.0f), 16777215u);
  // 0.5 * (2^24 - 1) = 8388607.5, + 0.5 = 8388608 exactly: the tie goes up.
  EXPECT_EQ(raster::depth24FromFloat(0.5f), 8388608u);
  // 2^-25 * (2^24 - 1) + 0.5 = 0.99999997: truncates to 0; 2^-24 gives 1.49999994 -> 1.
  EXPECT_EQ(raster::depth24FromFloat(std::ldexp(1.0f, -25)), 0u);
  EXPECT_EQ(raster::depth24FromFloat(std::ldexp(1.0f, -24)), 1u);
  // 1 - 2^-24: (2^24 - 1)(1 - 2^-24) + 0.5 = 16777214.50000006 -> 16777214.
  EXPECT_EQ(raster::depth24FromFloat(std::nextafter(1.0f, 0.0f)), 16777214u);
  // Back to float, d / (2^24 - 1) correctly rounded: 8388608 / 16777215 =
  // 0.5 + 2.98023241e-8, just past the midpoint 0.5 + 2^-25 of 0.5 and the
  // next float, so 0.5 + 2^-24; 1 / 16777215 = 5.96046483e-8, nearest float
  // 0x33800001 (2^-24 is 0x33800000); 16777214 / 16777215 = 1 - 5.96e-8,
  // which is the float 1 - 2^-24.
  EXPECT_EQ(raster::floatFromDepth24(8388608u), 0.5f + 0x1p-24f);
  EXPECT_EQ(std::bit_cast<uint32_t>(raster::floatFromDepth24(1u)), 0x33800001u);
  EXPECT_EQ(raster::floatFromDepth24(16777214u), 1.0f - 0x1p-24f);
  EXPECT_EQ(raster::floatFromDepth24(16777215u), 1.0f);
}

TEST(Depth24, EveryValueRoundTrips) {
  for (uint32_t d = 0; d <= raster::kDepth24Max; ++d) {
    const uint32_t back = raster::depth24FromFloat(raster::floatFromDepth24(d));
    if (back != d) FAIL() << "D24 value " << d << " came back as " << back;
  }
}

// The eight-lane float form of the D24 rule (precision.md, "D24 in float")
// against the scalar double form on every float of [0, 1] (about 1.07e9, a
// second at -O2); an unoptimized build takes every 61st and all of the
// powers of two and their neighbours, where the two branches of the float
// form meet.
TEST(Depth24, FloatFormIsTheRuleOnEveryFloat) {
#if defined(__OPTIMIZE__)
  constexpr uint32_t kStride = 1;
#else
  constexpr uint32_t kStride = 61;
#endif
  const uint32_t one = std::bit_cast<uint32_t>(1.0f);
  std::vector<uint32_t> edges;
  for (int e = -149; e <= 0; ++e) {
    const uint32_t p = std::bit_cast<uint32_t>(std::ldexp(1.0f, e));
    for (uint32_t d = 0; d < 64; ++d) {
      if (p >= d) edges.push_back(p - d);
      if (p + d <= one) edges.push_back(p + d);
    }
  }
  uint64_t wrong = 0, checked = 0;
  auto check = [&](const uint32_t(&bits)[8]) {
    raster::simd::f8 z;
    for (int i = 0; i < 8; ++i)
      z[i] = std::bit_cast<float>(bits[i]);
    const raster::simd::u8 k = raster::depth24FromFloat(z);
    for (int i = 0; i < 8; ++i) {
      ++checked;
      if (k[i] != raster::depth24FromFloat(z[i]) && ++wrong <= 4)
        ADD_FAILURE() << "z bits " << std::hex << bits[i] << std::dec << ": float form " << k[i]
                      << ", rule " << raster::depth24FromFloat(z[i]);
    }
  };
  uint32_t bits[8];
  for (uint64_t b = 0; b <= one; b += 8 * uint64_t{kStride}) {
    for (uint32_t i = 0; i < 8; ++i)
      bits[i] = static_cast<uint32_t>(std::min<uint64_t>(b + i * uint64_t{kStride}, one));
    check(bits);
  }
  for (size_t at = 0; at < edges.size(); at += 8) {
    for (size_t i = 0; i < 8; ++i)
      bits[i] = edges[std::min(at + i, edges.size() - 1)];
    check(bits);
  }
  EXPECT_EQ(wrong, 0u) << "of " << checked;
  // By hand: 0.5 -> 2^23 (the tie x - 1/2 = 8388607.5 rounds up: ceil), the
  // next float 0.5 + 2^-24 -> x - 1 = 2^23, 2^-25 -> ceil(1/2 - 1/2) = 0,
  // 2^-24 -> ceil(1 - 1/2) = 1, 3 * 2^-25 -> ceil(1.5 - 1/2) = 1 (the rule:
  // 1.49999996 truncated), 1 -> 2^24 - 1.
  const raster::simd::f8 z = {0.5f, 0.5f + 0x1p-24f, 0x1p-25f, 0x1p-24f, 0x3p-25f, 1.0f, 0.0f,
                              0.75f};
  const raster::simd::u8 k = raster::depth24FromFloat(z);
  const uint32_t want[8] = {8388608u, 8388608u, 0u, 1u, 1u, 16777215u, 0u, 12582911u};
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(k[i], want[i]) << "lane " << i;
}

TEST(Depth, ClampMapsNanAndNegativeZeroToPositiveZero) {
  EXPECT_EQ(std::bit_cast<uint32_t>(raster::clampDepth(-0.0f, 0.0f, 1.0f)), 0u);
  EXPECT_EQ(std::bit_cast<uint32_t>(raster::clampDepth(std::nanf(""), 0.0f, 1.0f)), 0u);
  EXPECT_EQ(raster::clampDepth(2.0f, 0.0f, 1.0f), 1.0f);
  EXPECT_EQ(raster::clampDepth(0.25f, 0.5f, 1.0f), 0.5f);
}

TEST(Depth, CompareFunctions) {
  using raster::CompareFunc;
  const struct {
    CompareFunc f;
    bool lt, eq, gt;
  } table[] = {
      {CompareFunc::Never, false, false, false},      {CompareFunc::Less, true, false, false},
      {CompareFunc::Equal, false, true, false},       {CompareFunc::LessEqual, true, true, false},
      {CompareFunc::Greater, false, false, true},     {CompareFunc::NotEqual, true, false, true},
      {CompareFunc::GreaterEqual, false, true, true}, {CompareFunc::Always, true, true, true}};
  for (const auto& row : table) {
    EXPECT_EQ(raster::compare(row.f, 1, 2), row.lt);
    EXPECT_EQ(raster::compare(row.f, 2, 2), row.eq);
    EXPECT_EQ(raster::compare(row.f, 3, 2), row.gt);
  }
}

// A full-screen triangle pair at constant NDC depth z (w = 1).
std::vector<glm::vec4> fullScreen(float z) {
  return {{-1, -1, z, 1}, {1, -1, z, 1}, {1, 1, z, 1}, {-1, -1, z, 1}, {1, 1, z, 1}, {-1, 1, z, 1}};
}

raster::PipelineState depthWrite() {
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = true;
  s.depth_stencil.depth_func = raster::CompareFunc::Always;
  return s;
}

void drawFullScreen(raster::Device& d, Target& t, const raster::PipelineState& s, float z) {
  const auto v = fullScreen(z);
  d.draw(t.fb, s, std::span<const glm::vec4>(v), shaders::ClipPositionVertex{},
         raster::NullFragment{});
}

TEST(Depth, DepthRangeMapsNdcToWindow) {
  Target t(16, 16);
  raster::Device d({.threads = 1});
  raster::PipelineState s = depthWrite();
  s.viewport.min_depth = 0.25f;
  s.viewport.max_depth = 0.5f;
  drawFullScreen(d, t, s, 0.0f);  // GL: z_w = 0.375
  EXPECT_EQ(t.ds.depthKeyAt(3, 3), raster::depth24FromFloat(0.375f));
  s = depthWrite();
  s.rasterizer.clip_depth = raster::ClipDepth::ZeroToOne;
  drawFullScreen(d, t, s, 0.25f);  // D3D: z_w = z_ndc
  EXPECT_EQ(t.ds.depthKeyAt(3, 3), raster::depth24FromFloat(0.25f));
}

TEST(Depth, DepthClampKeepsGeometryBeyondFar) {
  Target t(16, 16);
  raster::Device d({.threads = 1});
  t.ds.clear(0.5f, 0);
  raster::PipelineState s = depthWrite();
  drawFullScreen(d, t, s, 1.5f);  // beyond the far plane: clipped away
  EXPECT_EQ(t.ds.depthKeyAt(5, 5), raster::depth24FromFloat(0.5f));
  s.rasterizer.depth_clamp = true;
  drawFullScreen(d, t, s, 1.5f);  // kept, window depth clamped to 1
  EXPECT_EQ(t.ds.depthKeyAt(5, 5), raster::kDepth24Max);
}

TEST(DepthBias, ConstantUnitsD24) {
  Target t(16, 16);
  raster::Device d({.threads = 1});
  raster::PipelineState s = depthWrite();
  s.rasterizer.depth_bias = 3;  // 3 * 2^-24
  drawFullScreen(d, t, s, 0.0f);
  // (0.5 + 3 * 2^-24) * (2^24 - 1) + 0.5 = 8388610.99999982 -> 8388610.
  EXPECT_EQ(t.ds.depthKeyAt(0, 0), 8388610u);
}

TEST(DepthBias, ConstantUnitsD32FollowExponentOfMaxDepth) {
  Target t(16, 16, raster::DepthFormat::D32_FLOAT_S8_UINT);
  raster::Device d({.threads = 1});
  raster::PipelineState s = depthWrite();
  s.rasterizer.depth_bias = 4;
  drawFullScreen(d, t, s, 0.5f);  // z_w = 0.75, exponent -1: unit 2^(-1-23)
  EXPECT_EQ(t.ds.depthAt(0, 0), 0.75f + std::ldexp(1.0f, -22));
}

TEST(DepthBias, SlopeScaledAndClamped) {
  // Window depth 0.25 + 0.5 x / 256 across a 256-wide target: dz/dx = 2^-9.
  Target t(256, 256);
  raster::Device d({.threads = 1});
  const std::vector<glm::vec4> v = {{-1, 1, -0.5f, 1}, {1, 1, 0.5f, 1}, {-1, -1, -0.5f, 1}};
  raster::PipelineState s = depthWrite();
  s.rasterizer.slope_scaled_depth_bias = 2.0f;  // bias = 2 * 2^-9 = 2^-8
  d.draw(t.fb, s, std::span<const glm::vec4>(v), shaders::ClipPositionVertex{},
         raster::NullFragment{});
  // Pixel (0,0): z = 0.25 + 2^-10, + 2^-8 = 0.2548828125 -> 4276224 (by hand).
  EXPECT_EQ(t.ds.depthKeyAt(0, 0), 4276224u);
  s.rasterizer.depth_bias_clamp = std::ldexp(1.0f, -10);
  d.draw(t.fb, s, std::span<const glm::vec4>(v), shaders::ClipPositionVertex{},
         raster::NullFragment{});
  EXPECT_EQ(t.ds.depthKeyAt(0, 0), raster::depth24FromFloat(0.25f + std::ldexp(1.0f, -9)));
}

// Triangle setup of snapped window vertices without varyings; false for a
// degenerate or empty one.
bool setUp(const raster::WindowVertex (&v)[3], const raster::WindowTransform& t,
           raster::SetupTriangle& tri) {
  const int64_t area = raster::signedArea2(v[0], v[1], v[2]);
  if (area == 0) return false;
  raster::Plane<float> arena;
  return raster::setupTriangle(v, area > 0, true, 0, t, arena, tri) == raster::SetupResult::Ok;
}

// The slope of the bias, as precision.md writes it: dz/dx =
// fl(fl(dz1 (Y2 - Y0) - dz2 (Y1 - Y0)) x fl(1 / A)) x 256 in double (A twice
// the snapped area), then float; dz/dy likewise. Over random snapped
// triangles (slopes that are no powers of two) with slope scale 1 the
// triangle's bias is exactly max(|dz/dx|, |dz/dy|) of that form. (The
// one-division form N x 256 / A differs from it only in double's last bits:
// on these 4000 triangles it rounds to the same float every time.)
TEST(DepthBias, SlopeIsTheSnappedPlanesGradientAsWritten) {
  testing_support::Pcg32 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    raster::WindowVertex v[3];
    for (int k = 0; k < 3; ++k) {
      v[k].x = rng.range(0, 64 * 256);
      v[k].y = rng.range(0, 64 * 256);
      v[k].z = static_cast<float>(rng.range(0, 1 << 24)) / static_cast<float>(1 << 24);
      v[k].inv_w = 1.0f;
      v[k].varyings = nullptr;
    }
    raster::WindowTransform t{};
    t.area_x0 = 0, t.area_y0 = 0, t.area_x1 = 64, t.area_y1 = 64;
    t.has_depth = true;
    t.depth_format = raster::DepthFormat::D32_FLOAT_S8_UINT;
    t.slope_scaled_depth_bias = 1.0f;
    raster::SetupTriangle tri;
    if (!setUp(v, t, tri)) continue;
    const double dz1 = double(v[1].z) - double(v[0].z), dz2 = double(v[2].z) - double(v[0].z);
    const double ya = double(v[2].y - v[0].y), yb = double(v[1].y - v[0].y);
    const double xa = double(v[0].x - v[2].x), xb = double(v[1].x - v[0].x);
    const double nx = dz1 * ya - dz2 * yb, ny = dz1 * xa + dz2 * xb;
    const double inv = 1.0 / double(raster::signedArea2(v[0], v[1], v[2]));
    const float written = std::max(std::fabs(static_cast<float>(nx * inv * 256.0)),
                                   std::fabs(static_cast<float>(ny * inv * 256.0)));
    ASSERT_EQ(std::bit_cast<uint32_t>(tri.bias), std::bit_cast<uint32_t>(written))
        << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 3000);
}

TEST(DepthBounds, TestsTheStoredValue) {
  Target t(64, 64);
  raster::Device d({.threads = 1, .counters = true});
  drawFullScreen(d, t, depthWrite(), 0.0f);  // stored 0.5 everywhere
  // Left half stored 0.2 (z_ndc = -0.6).
  const std::vector<glm::vec4> left = {{-1, -1, -0.6f, 1}, {0, -1, -0.6f, 1}, {0, 1, -0.6f, 1},
                                       {-1, -1, -0.6f, 1}, {0, 1, -0.6f, 1},  {-1, 1, -0.6f, 1}};
  d.draw(t.fb, depthWrite(), std::span<const glm::vec4>(left), shaders::ClipPositionVertex{},
         raster::NullFragment{});
  raster::PipelineState s = testing_support::coverageCountState();
  s.depth_stencil.depth_bounds_test = true;
  s.depth_stencil.depth_bounds_min = 0.4f;
  s.depth_stencil.depth_bounds_max = 0.6f;
  const auto v = fullScreen(0.0f);
  const raster::DrawCounters c = d.draw(t.fb, s, std::span<const glm::vec4>(v),
                                        shaders::ClipPositionVertex{}, raster::NullFragment{});
  EXPECT_EQ(t.ds.stencilAt(10, 10), 0);  // stored 0.2: outside the bounds
  EXPECT_EQ(t.ds.stencilAt(50, 10), 1);  // stored 0.5: inside
  EXPECT_EQ(c.fragments_depth_bounds, 64u * 32u);
}

// Bounds at their edges. D32F: an upper bound of -0.0 is 0 (stored depths
// are clamped to +0), so only a stored 0 passes; its key 0x80000000 used to
// let every stored depth pass. D24: the bounds are ceil(min M) and
// floor(max M), M = 2^24 - 1; the float nearest 0x800000 / M is 0.5 + 2^-24,
// and (0.5 + 2^-24) M = 8388608.49999994, so as a lower bound it excludes
// the value it stands for (ceil: 8388609) and as an upper bound keeps it.
TEST(DepthBounds, NegativeZeroAndTheD24RoundingEdges) {
  raster::Device d({.threads = 1, .counters = true});
  raster::PipelineState s = testing_support::coverageCountState();
  s.depth_stencil.depth_bounds_test = true;
  const auto v = fullScreen(0.0f);
  {
    Target t(16, 16, raster::DepthFormat::D32_FLOAT_S8_UINT);
    drawFullScreen(d, t, depthWrite(), 0.0f);  // stored 0.5
    const std::vector<glm::vec4> left = {{-1, -1, -1, 1}, {0, -1, -1, 1}, {0, 1, -1, 1},
                                         {-1, -1, -1, 1}, {0, 1, -1, 1},  {-1, 1, -1, 1}};
    d.draw(t.fb, depthWrite(), std::span<const glm::vec4>(left), shaders::ClipPositionVertex{},
           raster::NullFragment{});  // stored 0 on the left
    s.depth_stencil.depth_bounds_min = 0.0f;
    s.depth_stencil.depth_bounds_max = -0.0f;
    const raster::DrawCounters c = d.draw(t.fb, s, std::span<const glm::vec4>(v),
                                          shaders::ClipPositionVertex{}, raster::NullFragment{});
    EXPECT_EQ(t.ds.stencilAt(2, 8), 1);
    EXPECT_EQ(t.ds.stencilAt(12, 8), 0);
    EXPECT_EQ(c.fragments_depth_bounds, 16u * 8u);
  }
  {
    Target t(16, 16);
    const float f = 0.5f + 0x1p-24f;
    t.ds.clear(f, 0);
    ASSERT_EQ(t.ds.depthKeyAt(3, 3), 0x800000u);
    s.depth_stencil.depth_bounds_min = f;
    s.depth_stencil.depth_bounds_max = 1.0f;
    EXPECT_EQ(d.draw(t.fb, s, std::span<const glm::vec4>(v), shaders::ClipPositionVertex{},
                     raster::NullFragment{})
                  .fragments_depth_bounds,
              256u);
    s.depth_stencil.depth_bounds_min = 0.0f;
    s.depth_stencil.depth_bounds_max = f;
    EXPECT_EQ(d.draw(t.fb, s, std::span<const glm::vec4>(v), shaders::ClipPositionVertex{},
                     raster::NullFragment{})
                  .fragments_depth_bounds,
              0u);
    EXPECT_EQ(t.ds.stencilAt(3, 3), 1);
  }
}

}  // namespace

namespace {

// The vectorized block form of the depth rule against the scalar reference,
// bit for bit, over random triangles, biases and depth ranges.
TEST(DepthInterpolation, BlockFormEqualsScalarRuleBitForBit) {
  testing_support::Pcg32 rng(3);
  for (int trial = 0; trial < 2000; ++trial) {
    raster::WindowVertex v[3];
    float clip[3][4];
    for (int k = 0; k < 3; ++k) {
      clip[k][0] = clip[k][1] = 0.0f;
      v[k].x = rng.range(-64 * 256, 128 * 256);
      v[k].y = rng.range(-64 * 256, 128 * 256);
      v[k].z = static_cast<float>(rng.range(0, 1 << 24)) / static_cast<float>(1 << 24);
      // Every fourth triangle of constant depth (one row serves its block),
      // every sixteenth at depth 0 (which the constant path leaves alone).
      if (trial % 4 == 0) v[k].z = trial % 16 == 0 ? 0.0f : v[0].z;
      v[k].inv_w = 1.0f;
      v[k].varyings = clip[k];
    }
    raster::WindowTransform t{};
    t.area_x0 = 0, t.area_y0 = 0, t.area_x1 = 64, t.area_y1 = 64;
    t.has_depth = true;
    t.depth_format = (trial & 1) ? raster::DepthFormat::D24_UNORM_S8_UINT
                                 : raster::DepthFormat::D32_FLOAT_S8_UINT;
    t.depth_bias = static_cast<int32_t>(rng.range(-8, 8));
    t.slope_scaled_depth_bias = static_cast<float>(rng.range(-4, 4)) / 2.0f;
    raster::SetupTriangle tri;
    if (!setUp(v, t, tri)) continue;
    const float lo = static_cast<float>(rng.range(0, 100)) / 400.0f, hi = 1.0f - lo;
    const int ox = 8 * static_cast<int>(rng.range(0, 7)),
              oy = 8 * static_cast<int>(rng.range(0, 7));
    int64_t eo[3], sx[3], sy[3];
    for (int k = 0; k < 3; ++k) {
      eo[k] = tri.edge[k].a * raster::pixelCenterFixed(ox) +
              tri.edge[k].b * raster::pixelCenterFixed(oy) + tri.edge[k].c;
      sx[k] = tri.edge[k].a * 256, sy[k] = tri.edge[k].b * 256;
    }
    float z[64];
    uint32_t keys[64];
    raster::interpolateBlockDepth(tri, eo[1], eo[2], sx[1], sy[1], sx[2], sy[2], 0xffu, lo, hi,
                                  t.depth_format, z, keys);
    for (int j = 0; j < 8; ++j) {
      for (int i = 0; i < 8; ++i) {
        const float ref = raster::interpolateDepth(tri, eo[1] + sx[1] * i + sy[1] * j,
                                                   eo[2] + sx[2] * i + sy[2] * j, lo, hi);
        ASSERT_EQ(std::bit_cast<uint32_t>(z[j * 8 + i]), std::bit_cast<uint32_t>(ref))
            << "trial " << trial;
        ASSERT_EQ(keys[j * 8 + i], raster::depthKey(t.depth_format, ref)) << "trial " << trial;
      }
    }
  }
}

}  // namespace

namespace {

// The rule of docs/precision.md section 5 evaluated here from the clip-space
// vertices, operation by operation (viewport z = fl(fl(z / w) 0.5) + 0.5,
// the snapped x and y, setup's vertex order, e_k fl(1/A), the double sum
// left to right, the clamps), must be every stored depth, bit for bit, on
// D32F (the float's bits) and D24 (its conversion), through Device::draw.
TEST(DepthInterpolation, StoredDepthIsTheRuleBitForBit) {
  struct Vert {
    glm::vec4 clip;
  };
  const int w = 64, h = 64;
  testing_support::Pcg32 rng(5);
  size_t checked = 0, mismatched = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const raster::DepthFormat format = trial % 2 == 0 ? raster::DepthFormat::D32_FLOAT_S8_UINT
                                                      : raster::DepthFormat::D24_UNORM_S8_UINT;
    std::vector<glm::vec4> tri;
    for (int k = 0; k < 3; ++k) {
      const float wc = 0.5f + static_cast<float>(rng.range(0, 4096)) / 512.0f;
      const glm::vec2 win(static_cast<float>(rng.range(0, w * 256)) / 256.0f,
                          static_cast<float>(rng.range(0, h * 256)) / 256.0f);
      const float ndc_z = static_cast<float>(rng.range(-1000000, 1000000)) / 1000003.0f;
      tri.push_back(testing_support::windowToClip(win, ndc_z, wc, w, h));
    }
    Target t(w, h, format);
    t.ds.clear(1.0f, 0);
    raster::PipelineState s;
    s.rasterizer.cull = raster::CullMode::None;
    s.depth_stencil.depth_test = true;
    s.depth_stencil.depth_write = true;
    s.depth_stencil.depth_func = raster::CompareFunc::Always;
    raster::Device device({.threads = 1});
    const std::vector<uint32_t> idx = {0, 1, 2};
    testing_support::drawClip(device, t, s, tri, idx);
    int64_t X[3], Y[3];
    float Z[3];
    for (int k = 0; k < 3; ++k) {
      const glm::vec4 c = tri[k];
      X[k] = raster::snapToFixed((c.x / c.w) * (w / 2.0f) + w / 2.0f);
      Y[k] = raster::snapToFixed((c.y / c.w) * (-h / 2.0f) + h / 2.0f);
      Z[k] = (c.z / c.w) * 0.5f + 0.5f;
    }
    int order[3] = {0, 1, 2};
    int64_t area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
    if (area2 == 0) continue;
    if (area2 < 0) {
      std::swap(order[1], order[2]);
      area2 = -area2;
    }
    const double inv_area2 = 1.0 / static_cast<double>(area2);
    const double z0 = Z[order[0]], dz1 = static_cast<double>(Z[order[1]]) - z0,
                 dz2 = static_cast<double>(Z[order[2]]) - z0;
    const float zmin = std::min({Z[0], Z[1], Z[2]}), zmax = std::max({Z[0], Z[1], Z[2]});
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int64_t px = x * 256 + 128, py = y * 256 + 128;
        int64_t e[3];
        bool inside = true;
        for (int k = 0; k < 3; ++k) {
          const int i = order[(k + 1) % 3], j = order[(k + 2) % 3];
          e[k] = (X[j] - X[i]) * (py - Y[i]) - (Y[j] - Y[i]) * (px - X[i]);
          inside = inside && e[k] > 0;  // strictly inside: no fill-rule question
        }
        if (!inside) continue;
        const double b1 = static_cast<double>(e[1]) * inv_area2,
                     b2 = static_cast<double>(e[2]) * inv_area2;
        float z = static_cast<float>(z0 + b1 * dz1 + b2 * dz2);
        z = std::clamp(z, zmin, zmax) + 0.0f;
        z = std::clamp(z, 0.0f, 1.0f);
        const uint32_t key = format == raster::DepthFormat::D24_UNORM_S8_UINT
                                 ? raster::depth24FromFloat(z)
                                 : std::bit_cast<uint32_t>(z);
        mismatched += t.ds.depthKeyAt(x, y) != key;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 10000u);
  EXPECT_EQ(mismatched, 0u) << "of " << checked;
}

}  // namespace
