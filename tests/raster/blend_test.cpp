// Blending per format class through the draw path: hand-computed values at
// the edges (saturation, 2^24 in float32, half overflow, denormals, NaN,
// signed zero, integer saturate/wrap), every factor once per class against
// the scalar reference, and all 65,536 UNORM8 products under each model
// (docs/precision.md, "Blending").
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "raster/blend.hpp"
#include "raster/blend_probe.hpp"
#include "raster/convert.hpp"
#include "raster/texel.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using raster::BlendFactor;
using raster::BlendOp;
using raster::ColorFormat;

// Writes one colour (or integer) to every fragment.
struct Solid {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  glm::vec4 color{0.0f};
  glm::ivec4 icolor{0};
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<1>& out) const {
    out.color[0] = color;
    out.icolor[0] = icolor;
  }
};

const std::vector<glm::vec4> kFullScreen = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1},
                                            {-1, -1, 0, 1}, {1, 1, 0, 1},  {-1, 1, 0, 1}};

raster::PipelineState blendState(BlendOp op, BlendFactor src, BlendFactor dst) {
  raster::PipelineState s;
  s.blend[0] = {true, op, op, src, dst, src, dst};
  return s;
}

template <class FS>
void drawOnce(raster::ColorSurface& target, const raster::PipelineState& s, const FS& fs,
              const raster::PrecisionModel& model = raster::referenceModel()) {
  raster::Device d({.threads = 1, .precision = model});
  raster::Framebuffer fb;
  fb.color[0] = &target;
  d.draw(fb, s, std::span<const glm::vec4>(kFullScreen), shaders::ClipPositionVertex{}, fs);
}

TEST(Blend, Rgba8SrcAlphaOverByHand) {
  raster::ColorSurface t(8, 8);
  t.clear({0, 0, 255, 255});
  drawOnce(t, blendState(BlendOp::Add, BlendFactor::SrcAlpha, BlendFactor::OneMinusSrcAlpha),
           Solid{glm::vec4(1.0f, 0.0f, 0.0f, 0.5f)});
  // rgb: 0.5 * (1, 0, 0) + 0.5 * (0, 0, 1) = (0.5, 0, 0.5) -> 128 (127.5, the one tie);
  // a: 0.5 * 0.5 + 0.5 * 1 = 0.75 -> 191.25 -> 191.
  const uint8_t* p = t.row(3) + 12;
  EXPECT_EQ(p[0], 128);
  EXPECT_EQ(p[1], 0);
  EXPECT_EQ(p[2], 128);
  EXPECT_EQ(p[3], 191);
}

TEST(Blend, UnormInputsAndResultSaturate) {
  raster::ColorSurface t(8, 8);
  t.clear({200, 10, 0, 255});
  // Source 3.0 clamps to 1 before blending; 200/255 + 1 clamps to 1 after.
  drawOnce(t, blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One),
           Solid{glm::vec4(3.0f, -1.0f, 0.25f, 0.0f)});
  const uint8_t* p = t.row(0);
  EXPECT_EQ(p[0], 255);
  EXPECT_EQ(p[1], 10);
  EXPECT_EQ(p[2], 64);  // 63.75 -> 64
  EXPECT_EQ(p[3], 255);
  drawOnce(t, blendState(BlendOp::Subtract, BlendFactor::One, BlendFactor::One),
           Solid{glm::vec4(0.0f)});
  EXPECT_EQ(t.row(0)[1], 0);  // 0 - 10/255 clamps to 0
}

// Every 64 pixels of a 512-pixel row share one source, vs[8 y + x / 64],
// in every channel.
struct SpanSource {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const std::vector<float>* vs = nullptr;
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const size_t i = 8 * static_cast<size_t>(in.y) + static_cast<size_t>(in.x / 64);
    out.color[0] = glm::vec4((*vs)[i]);
  }
};

float floatFromBits(uint32_t b) {
  return std::bit_cast<float>(b);
}

// The additive kernel adds bytes where 255 v is clear of a tie
// (docs/precision.md 11, "additive RGBA8 as bytes"): against the float rule
// on every destination byte, for sources around every tie (k + 1/2)/255 and
// the kernel's margin, and a stride through [0, 1], under each rounding.
// Sources within 16 ulps of every tie (j + 1/2)/255 and 4 ulps of both of
// the byte forms' margins (j + 1/2 -+ 2^-12)/255, a stride through [0, 1],
// and NaN, -0, 2, -1; padded to whole rows of eight.
std::vector<float> sourcesAroundTies() {
  std::vector<float> vs = {0.0f, -0.0f, 1.0f, 2.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()};
  auto around = [&](float c, int ulps) {
    for (int d = -ulps; d <= ulps; ++d)
      vs.push_back(floatFromBits(static_cast<uint32_t>(std::bit_cast<int32_t>(c) + d)));
  };
  for (int j = 0; j < 255; ++j) {
    const float tie = (static_cast<float>(j) + 0.5f) / 255.0f;
    around(tie, 16);
    around((static_cast<float>(j) + 0.5f - 0x1p-12f) / 255.0f, 4);
    around((static_cast<float>(j) + 0.5f + 0x1p-12f) / 255.0f, 4);
  }
  for (uint32_t b = 0; b < 0x3f800000u; b += 0x3f800000u / 2048)
    vs.push_back(floatFromBits(b));
  vs.resize((vs.size() + 7) / 8 * 8, 0.0f);
  return vs;
}

constexpr raster::UnormRounding kRoundings[] = {raster::UnormRounding::NearestEven,
                                                raster::UnormRounding::AddHalfTruncate,
                                                raster::UnormRounding::Gallivm};

raster::PrecisionModel modelRounding(raster::UnormRounding rounding) {
  raster::PrecisionModel model = raster::referenceModel();
  model.unorm_rounding = rounding;
  return model;
}

TEST(Blend, AdditiveRgba8AsBytesIsTheFloatRuleAtEveryTie) {
  const std::vector<float> vs = sourcesAroundTies();
  const int rows = static_cast<int>(vs.size() / 8);
  for (raster::UnormRounding rounding : kRoundings) {
    const raster::PrecisionModel model = modelRounding(rounding);
    // Channel c of pixel x holds destination byte (4x + c) mod 256.
    raster::ColorSurface t(512, rows);
    for (int y = 0; y < rows; ++y)
      for (int k = 0; k < 2048; ++k)
        t.row(y)[k] = static_cast<uint8_t>(k);
    raster::Device d({.threads = 1, .precision = model});
    raster::Framebuffer fb;
    fb.color[0] = &t;
    d.draw(fb, blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One),
           std::span<const glm::vec4>(kFullScreen), shaders::ClipPositionVertex{}, SpanSource{&vs});
    int naive_differs = 0;
    for (size_t i = 0; i < vs.size(); ++i) {
      const float v = vs[i];
      const uint8_t* p = t.row(static_cast<int>(i / 8)) + 256 * (i % 8);
      const float c = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
      const float near = std::nearbyint(c * 255.0f);
      for (int k = 0; k < 256; ++k) {
        const float sum = c + raster::floatFromUnorm(static_cast<uint32_t>(k), 8);
        const uint32_t rule =
            raster::unormFromFloat(sum > 0.0f ? (sum < 1.0f ? sum : 1.0f) : 0.0f, 8, rounding);
        naive_differs += std::min(static_cast<int>(near) + k, 255) != static_cast<int>(rule);
        ASSERT_EQ(p[k], rule) << "v " << v << " bits " << std::hex << std::bit_cast<uint32_t>(v)
                              << std::dec << " k " << k << " rounding "
                              << static_cast<int>(rounding);
      }
    }
    // Near the ties the byte sum is wrong, so the kernel must have refused it there.
    EXPECT_GT(naive_differs, 1000) << static_cast<int>(rounding);
  }
}

// Columns 0-3 write fl(0.5/255), columns 4-7 write 0.5.
struct TieColumns {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    out.color[0] = glm::vec4(in.x < 4 ? std::bit_cast<float>(0x3b008081u) : 0.5f);
  }
};

// Hand-computed: fl(0.5/255) = 0x3b008081 and 0.5 are ties of fl(255 v)
// (0.5 and 127.5 exactly, which rne takes to 0 and 128), where the float sum
// rounds the other way: under NearestEven 0x3b008081 + k/255 gives k + 1 for
// k = 0, 1, 2, 100 (the byte sum k), 0.5 + 1/255 gives 128 and 0.5 + 2/255
// 129 (the byte sum 129 and 130).
TEST(Blend, AdditiveRgba8AtTiesByHand) {
  raster::ColorSurface t(8, 8);
  const uint8_t ks[8] = {0, 1, 2, 100, 1, 2, 0, 0};
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 4; ++c)
        t.row(y)[4 * x + c] = ks[x];
  // One triangle over the whole surface, so every block row is full and
  // takes the kernel's row form (the quad's diagonal would split them).
  const std::vector<glm::vec4> cover = {{-1, -1, 0, 1}, {3, -1, 0, 1}, {-1, 3, 0, 1}};
  raster::Device d({.threads = 1});
  raster::Framebuffer fb;
  fb.color[0] = &t;
  d.draw(fb, blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One),
         std::span<const glm::vec4>(cover), shaders::ClipPositionVertex{}, TieColumns{});
  const uint8_t expect[8] = {1, 2, 3, 101, 128, 129, 128, 128};
  for (int x = 0; x < 8; ++x)
    EXPECT_EQ(t.row(5)[4 * x + 2], expect[x]) << x;
}

// A plain RGBA8 write under NearestEven stores rne(fl(255 v)) where that is
// clear of a tie (docs/precision.md 11, "Plain RGBA8 writes in float"):
// against the rule, rne of the exact product, for the sources of the
// additive test, under each rounding (the other two take the float product
// by their rule anyway).
TEST(Blend, PlainRgba8WriteInFloatIsTheRuleAtEveryTie) {
  const std::vector<float> vs = sourcesAroundTies();
  const int rows = static_cast<int>(vs.size() / 8);
  for (raster::UnormRounding rounding : kRoundings) {
    const raster::PrecisionModel model = modelRounding(rounding);
    raster::ColorSurface t(512, rows);
    raster::Device d({.threads = 1, .precision = model});
    raster::Framebuffer fb;
    fb.color[0] = &t;
    d.draw(fb, raster::PipelineState{}, std::span<const glm::vec4>(kFullScreen),
           shaders::ClipPositionVertex{}, SpanSource{&vs});
    int float_differs = 0;
    for (size_t i = 0; i < vs.size(); ++i) {
      const float c = vs[i] > 0.0f ? (vs[i] < 1.0f ? vs[i] : 1.0f) : 0.0f;
      const uint32_t rule = raster::unormFromFloat(c, 8, rounding);
      float_differs += static_cast<uint32_t>(std::nearbyint(c * 255.0f)) != rule;
      const uint8_t* p = t.row(static_cast<int>(i / 8)) + 256 * (i % 8);
      for (int k = 0; k < 256; ++k)
        ASSERT_EQ(p[k], rule) << "v bits " << std::hex << std::bit_cast<uint32_t>(vs[i]) << std::dec
                              << " pixel byte " << k << " rounding " << static_cast<int>(rounding);
    }
    // rne(fl(255 v)) is not the NearestEven rule near its ties, so the
    // kernel must have refused the float form there.
    if (rounding == raster::UnormRounding::NearestEven) {
      EXPECT_GT(float_differs, 0);
    }
  }
}

// By hand: fl(0.5/255) = 0x3b008081 has fl(255 v) = 0.5 exactly, which rne
// takes to 0, but 255 v itself is above 1/2, so the NearestEven rule writes 1;
// 0.5 gives 127.5 exactly in both, and 128.
TEST(Blend, PlainRgba8WriteAtATieByHand) {
  raster::ColorSurface t(8, 8);
  const std::vector<glm::vec4> cover = {{-1, -1, 0, 1}, {3, -1, 0, 1}, {-1, 3, 0, 1}};
  raster::Device d({.threads = 1});
  raster::Framebuffer fb;
  fb.color[0] = &t;
  d.draw(fb, raster::PipelineState{}, std::span<const glm::vec4>(cover),
         shaders::ClipPositionVertex{}, TieColumns{});
  for (int x = 0; x < 8; ++x)
    EXPECT_EQ(t.row(5)[4 * x + 1], x < 4 ? 1 : 128) << x;
}

TEST(Blend, Float32CountingIsExactBelow2To24AndRoundsAbove) {
  raster::ColorSurface t(8, 8, ColorFormat::R32F);
  const auto add = blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One);
  t.clearColor(glm::vec4(16777215.0f));  // 2^24 - 1
  drawOnce(t, add, Solid{glm::vec4(1.0f)});
  EXPECT_EQ(t.texel(1, 1).r, 16777216.0f);  // 2^24 - 1 + 1 = 2^24, exact
  drawOnce(t, add, Solid{glm::vec4(1.0f)});
  EXPECT_EQ(t.texel(1, 1).r, 16777216.0f);  // 2^24 + 1 is a tie: to even, 2^24
  drawOnce(t, add, Solid{glm::vec4(3.0f)});
  EXPECT_EQ(t.texel(1, 1).r, 16777220.0f);  // 2^24 + 3 is a tie: to even, 2^24 + 4
}

TEST(Blend, HalfOverflowFollowsTheModel) {
  const auto add = blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One);
  raster::ColorSurface t(8, 8, ColorFormat::RGBA16F);
  t.clearColor(glm::vec4(60000.0f, 1.0f, 0.0f, 1.0f));
  drawOnce(t, add, Solid{glm::vec4(60000.0f, 0x1p-11f, 0.0f, 0.0f)});
  EXPECT_TRUE(std::isinf(t.texel(0, 0).r));  // 120000 -> infinity (nearest)
  EXPECT_EQ(t.texel(0, 0).g, 1.0f);          // 1 + 2^-11: tie to even, 1
  t.clearColor(glm::vec4(60000.0f, 1.0f, 0.0f, 1.0f));
  drawOnce(t, add, Solid{glm::vec4(60000.0f, 3 * 0x1p-11f, 0.0f, 0.0f)}, raster::d3d11Model());
  EXPECT_EQ(t.texel(0, 0).r, 65504.0f);         // toward zero: the largest finite half
  EXPECT_EQ(t.texel(0, 0).g, 1.0f + 0x1p-10f);  // 1 + 3/2048 truncated
}

TEST(Blend, DenormalsKeptOrFlushedInFloatBlending) {
  const auto add = blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One);
  raster::ColorSurface t(8, 8, ColorFormat::R32F);
  t.clearColor(glm::vec4(0.0f));
  drawOnce(t, add, Solid{glm::vec4(0x1p-130f)});
  EXPECT_EQ(t.texel(0, 0).r, 0x1p-130f);
  t.clearColor(glm::vec4(0x1p-126f));
  // d3d11: the destination stays (normal), 2^-126 * 0.5 as a product is flushed.
  drawOnce(t, blendState(BlendOp::Add, BlendFactor::Zero, BlendFactor::SrcColor),
           Solid{glm::vec4(0.5f)}, raster::d3d11Model());
  EXPECT_EQ(std::bit_cast<uint32_t>(t.texel(0, 0).r), 0u);
}

// Data movement keeps denormals under every model (D3D11 3.1.3): a plain
// write and a clear store 2^-130 as it is under d3d11 and llvmpipe, where
// the ONE/ONE blend of the same value onto +0 flushes it (an addition).
// Gallivm computes no term for ONE/ZERO and ZERO/ONE, so there the value
// moves: ONE/ZERO stores -1e-40 as it is. Half targets under llvmpipe blend
// with float32 denormals kept: ONE/ONE of -1e-40 onto +0 is -1e-40, stored
// as the half -0 (0x8000), where d3d11 flushes first and stores +0; and
// ZERO/SRC_COLOR of a destination of infinity by -1e-40 is -infinity
// (0xfc00), where a flushed factor would give NaN. All of them differed
// from llvmpipe before (SpecialInputs.SignedZerosDenormalsInfinitiesAndNanEqualLlvmpipe).
TEST(Blend, DataMovementKeepsDenormalsAndHalfTargetsBlendThemUnderLlvmpipe) {
  const auto add = blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One);
  const raster::PipelineState plain;
  for (const raster::PrecisionModel& m : {raster::d3d11Model(), raster::llvmpipeModel()}) {
    raster::ColorSurface t(8, 8, ColorFormat::R32F);
    t.clearColor(glm::vec4(0x1p-130f), m);
    EXPECT_EQ(t.texel(0, 0).r, 0x1p-130f);
    t.clearColor(glm::vec4(0.0f), m);
    drawOnce(t, plain, Solid{glm::vec4(0x1p-130f)}, m);
    EXPECT_EQ(t.texel(0, 0).r, 0x1p-130f);
    t.clearColor(glm::vec4(0.0f), m);
    drawOnce(t, add, Solid{glm::vec4(0x1p-130f)}, m);
    EXPECT_EQ(std::bit_cast<uint32_t>(t.texel(0, 0).r), 0u);
  }
  // Four channels: on one, ONE/ZERO is a lerp (GallivmFormsFor...).
  raster::ColorSurface rgba(8, 8, ColorFormat::RGBA32F);
  rgba.clearColor(glm::vec4(1.0f));
  drawOnce(rgba, blendState(BlendOp::Add, BlendFactor::One, BlendFactor::Zero),
           Solid{glm::vec4(-1e-40f)}, raster::llvmpipeModel());
  EXPECT_EQ(rgba.texel(0, 0).r, -1e-40f);
  auto halfCode = [](const raster::ColorSurface& h) {
    uint16_t code;
    std::memcpy(&code, h.row(0), 2);
    return code;
  };
  for (const bool llvmpipe : {true, false}) {
    const raster::PrecisionModel m = llvmpipe ? raster::llvmpipeModel() : raster::d3d11Model();
    raster::ColorSurface h(8, 8, ColorFormat::RGBA16F);
    h.clearColor(glm::vec4(0.0f), m);
    drawOnce(h, add, Solid{glm::vec4(-1e-40f)}, m);
    EXPECT_EQ(halfCode(h), llvmpipe ? 0x8000u : 0x0000u);
    h.clearColor(glm::vec4(std::numeric_limits<float>::infinity()), m);
    drawOnce(h, blendState(BlendOp::Add, BlendFactor::Zero, BlendFactor::SrcColor),
             Solid{glm::vec4(-1e-40f)}, m);
    if (llvmpipe) {
      EXPECT_EQ(halfCode(h), 0xfc00u);
    } else {
      EXPECT_EQ(halfCode(h) & 0x7c00u, 0x7c00u);  // NaN: infinity times a flushed zero
      EXPECT_NE(halfCode(h) & 0x3ffu, 0u);
    }
  }
}

// llvmpipe's forms for targets with fewer channels, by hand (each differed
// from llvmpipe before: FloatBlend.EveryModeEqualsLlvmpipeUnderItsModel/R32f,
// /Rg16f, /R16Unorm):
// - one channel (R32F), a complementary pair with ADD is a lerp: ONE/ZERO
//   with s = 1, d = 16777218 is fma(1, fl(1 - 16777218), d) = d - 16777216 = 2
//   (s - d = -16777217 rounds to even), where the products give 1; ZERO/ONE
//   with s = 1, d = fl(1/3) is fma(1, fl(d - 1), 1): d - 1 = -0.66666665673
//   is a tie between two floats and goes to 0x3f2aaaaa, so 0x3eaaaaac, one ulp
//   above d; SUBTRACT with ONE/ZERO is (s + d) - d = 2 too;
// - no destination alpha (RG16F): ONE_MINUS_DST_ALPHA is the constant ZERO,
//   so ZERO/ONE_MINUS_DST_ALPHA is +0 where d x (1 - 1) = -1 x +0 gives -0;
// - 16-bit UNORM (R16) in 16-bit integers: the source and constant by the
//   magic-number rule (0.3 -> 0x4ccc where the exact product 19660.50078
//   rounds to 0x4ccd; 0.5 -> 0x8000; fl(1/3) -> 0x5555), products
//   m(a, b) = (ab + (ab >> 16) + 0x8000) >> 16: ZERO/SRC_COLOR of d = 0x5555
//   by s = 0.5 is m(0x5555, 0x8000) = 0x2aab; ZERO/ONE_MINUS_SRC_COLOR of
//   d = 0xffff by 0.5 is m(0xffff, ~0x8000) = 0x7fff (float: 32767.5, to
//   even 0x8000).
TEST(Blend, GallivmFormsForOneChannelNoAlphaAnd16BitUnorm) {
  const raster::PrecisionModel lp = raster::llvmpipeModel();
  raster::ColorSurface r(8, 8, ColorFormat::R32F);
  r.clearColor(glm::vec4(16777218.0f), lp);
  drawOnce(r, blendState(BlendOp::Add, BlendFactor::One, BlendFactor::Zero), Solid{glm::vec4(1.0f)},
           lp);
  EXPECT_EQ(r.texel(0, 0).r, 2.0f);
  r.clearColor(glm::vec4(16777218.0f), lp);
  drawOnce(r, blendState(BlendOp::Subtract, BlendFactor::One, BlendFactor::Zero),
           Solid{glm::vec4(1.0f)}, lp);
  EXPECT_EQ(r.texel(0, 0).r, 2.0f);
  r.clearColor(glm::vec4(16777218.0f));
  drawOnce(r, blendState(BlendOp::Add, BlendFactor::One, BlendFactor::Zero),
           Solid{glm::vec4(1.0f)});
  EXPECT_EQ(r.texel(0, 0).r, 1.0f);  // the products
  const float third = 0.333333343f;
  EXPECT_EQ(std::bit_cast<uint32_t>(third), 0x3eaaaaabu);
  r.clearColor(glm::vec4(third), lp);
  drawOnce(r, blendState(BlendOp::Add, BlendFactor::Zero, BlendFactor::One), Solid{glm::vec4(1.0f)},
           lp);
  EXPECT_EQ(std::bit_cast<uint32_t>(r.texel(0, 0).r), 0x3eaaaaacu);

  raster::ColorSurface rg(8, 8, ColorFormat::RG16F);
  rg.clearColor(glm::vec4(-1.0f), lp);
  drawOnce(rg, blendState(BlendOp::Add, BlendFactor::Zero, BlendFactor::OneMinusDstAlpha),
           Solid{glm::vec4(0.0f)}, lp);
  uint16_t code;
  std::memcpy(&code, rg.row(0), 2);
  EXPECT_EQ(code, 0x0000u);

  EXPECT_EQ(raster::unormFromFloat(0.3f, 16, raster::UnormRounding::Gallivm), 0x4cccu);
  EXPECT_EQ(raster::unormFromFloat(0.3f, 16, raster::UnormRounding::NearestEven), 0x4ccdu);
  EXPECT_EQ(raster::unormFromFloat(0.5f, 16, raster::UnormRounding::Gallivm), 0x8000u);
  EXPECT_EQ(raster::unormFromFloat(third, 16, raster::UnormRounding::Gallivm), 0x5555u);
  EXPECT_EQ(raster::unormFromFloat(1.0f, 16, raster::UnormRounding::Gallivm), 0xffffu);
  raster::ColorSurface u(8, 8, ColorFormat::R16_UNORM);
  auto stored = [&] {
    uint16_t v;
    std::memcpy(&v, u.row(0), 2);
    return v;
  };
  u.clearColor(glm::vec4(third), lp);
  EXPECT_EQ(stored(), 0x5555u);
  drawOnce(u, blendState(BlendOp::Add, BlendFactor::Zero, BlendFactor::SrcColor),
           Solid{glm::vec4(0.5f)}, lp);
  EXPECT_EQ(stored(), 0x2aabu);
  u.clearColor(glm::vec4(1.0f), lp);
  drawOnce(u, blendState(BlendOp::Add, BlendFactor::Zero, BlendFactor::OneMinusSrcColor),
           Solid{glm::vec4(0.5f)}, lp);
  EXPECT_EQ(stored(), 0x7fffu);
  u.clearColor(glm::vec4(1.0f));
  drawOnce(u, blendState(BlendOp::Add, BlendFactor::Zero, BlendFactor::OneMinusSrcColor),
           Solid{glm::vec4(0.5f)});
  EXPECT_EQ(stored(), 0x8000u);  // in float: 0.5 x 65535 = 32767.5, to even
  // R8 in 8-bit integers, one channel: SRC_COLOR/ONE_MINUS_SRC_COLOR of
  // s = 0.5 (128) onto 0 is the lerp 0 + ((129 x 128 + 128) >> 8) = 65, the
  // weight 128 + (128 >> 7); the products m(128, 128) + m(0, 127) give 64;
  // ONE_MINUS_SRC_COLOR/SRC_COLOR onto 85 is 128 + ((129 x -43 + 128) >> 8) =
  // 128 - 22 = 106, the shift flooring.
  raster::ColorSurface r8(8, 8, ColorFormat::R8_UNORM);
  r8.clearColor(glm::vec4(0.0f), lp);
  drawOnce(r8, blendState(BlendOp::Add, BlendFactor::SrcColor, BlendFactor::OneMinusSrcColor),
           Solid{glm::vec4(0.5f)}, lp);
  EXPECT_EQ(r8.row(0)[0], 65);
  r8.clearColor(glm::vec4(85.0f / 255.0f), lp);
  drawOnce(r8, blendState(BlendOp::Add, BlendFactor::OneMinusSrcColor, BlendFactor::SrcColor),
           Solid{glm::vec4(0.5f)}, lp);
  EXPECT_EQ(r8.row(0)[0], 106);
  raster::ColorSurface rgba8(8, 8);
  rgba8.clear({0, 0, 0, 0});
  drawOnce(rgba8, blendState(BlendOp::Add, BlendFactor::SrcColor, BlendFactor::OneMinusSrcColor),
           Solid{glm::vec4(0.5f)}, lp);
  EXPECT_EQ(rgba8.row(0)[0], 64);  // four channels: the products
}

// llvmpipe's float blend (FloatBlend::Gallivm) by hand: a ZERO factor is no
// product and a +0 term no addition, so ZERO/ZERO is +0 where the products
// give -0 + -0 = -0, and ZERO/SRC_COLOR keeps d sc = -1 x +0 = -0 where the
// products give +0 + -0 = +0; equal factors are factored out: SRC_COLOR/
// SRC_COLOR with s = 0.33333334, d = 65519 is fl(fl(s + d) s) =
// 21839.77734375 where fl(fl(s s) + fl(d s)) = 21839.779296875 (each
// rounding worked in exact binary by hand, checked in double); MIN takes
// the values as they are.
TEST(Blend, GallivmFactorsOutEqualFactorsAndNeverMultipliesByZeroOrOne) {
  using raster::BlendFactor;
  using raster::BlendOp;
  const auto D = raster::Denormals::FlushToZero;
  const float neg0 = -0.0f;
  EXPECT_TRUE(std::signbit(raster::blendEquation(BlendOp::Add, -1.0f, 0.0f, -65504.0f, 0.0f, D)));
  const float zz = raster::blendGallivm(BlendOp::Add, BlendFactor::Zero, BlendFactor::Zero, -1.0f,
                                        0.0f, -65504.0f, 0.0f, D);
  EXPECT_EQ(std::bit_cast<uint32_t>(zz), 0u);
  // ZERO/SRC_COLOR: sf = 0, df = s = +0.
  EXPECT_FALSE(std::signbit(raster::blendEquation(BlendOp::Add, 0.0f, 0.0f, -1.0f, 0.0f, D)));
  const float zs = raster::blendGallivm(BlendOp::Add, BlendFactor::Zero, BlendFactor::SrcColor,
                                        0.0f, 0.0f, -1.0f, 0.0f, D);
  EXPECT_EQ(std::bit_cast<uint32_t>(zs), std::bit_cast<uint32_t>(neg0));
  const float s = 0.33333334f, d = 65519.0f;
  EXPECT_EQ(raster::blendGallivm(BlendOp::Add, BlendFactor::SrcColor, BlendFactor::SrcColor, s, s,
                                 d, s, D),
            21839.77734375f);
  EXPECT_EQ(raster::blendEquation(BlendOp::Add, s, s, d, s, D), 21839.779296875f);
  // SUBTRACT with ONE/ONE factored: (s - d) x 1 is s - d, no product.
  EXPECT_EQ(raster::blendGallivm(BlendOp::Subtract, BlendFactor::One, BlendFactor::One, 3.0f, 1.0f,
                                 0.5f, 1.0f, D),
            2.5f);
  EXPECT_EQ(raster::blendGallivm(BlendOp::Min, BlendFactor::SrcColor, BlendFactor::DstColor, 3.0f,
                                 3.0f, 0.5f, 0.5f, D),
            0.5f);
}

TEST(Blend, NanAndSignedZeroRules) {
  raster::ColorSurface t(8, 8, ColorFormat::R32F);
  t.clearColor(glm::vec4(2.0f));
  drawOnce(t, blendState(BlendOp::Max, BlendFactor::One, BlendFactor::One), Solid{glm::vec4(NAN)});
  EXPECT_EQ(t.texel(0, 0).r, 2.0f);  // Max(NaN, d) = d
  drawOnce(t, blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One), Solid{glm::vec4(NAN)});
  EXPECT_TRUE(std::isnan(t.texel(0, 0).r));  // Add propagates NaN
  t.clearColor(glm::vec4(-0.0f));
  drawOnce(t, blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One),
           Solid{glm::vec4(-0.0f)});
  EXPECT_EQ(std::bit_cast<uint32_t>(t.texel(0, 0).r), 0x80000000u);  // -0 + -0 = -0
  drawOnce(t, blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One), Solid{glm::vec4(0.0f)});
  EXPECT_EQ(std::bit_cast<uint32_t>(t.texel(0, 0).r), 0u);  // +0 + -0 = +0
}

// MIN through a draw, by hand: the smaller, with the factors ignored (ZERO
// and ZERO would give 0 if they were applied); d when either is NaN (so NaN
// stays where it was stored); of equal zeros, d: min(-0, +0) = +0 and
// min(+0, -0) = -0.
TEST(Blend, MinTakesTheSmallerAndDOnNanOrEqualZeros) {
  raster::ColorSurface t(8, 8, ColorFormat::R32F);
  const auto min = blendState(BlendOp::Min, BlendFactor::Zero, BlendFactor::Zero);
  t.clearColor(glm::vec4(2.0f));
  drawOnce(t, min, Solid{glm::vec4(3.0f)});
  EXPECT_EQ(t.texel(0, 0).r, 2.0f);
  drawOnce(t, min, Solid{glm::vec4(-1.5f)});
  EXPECT_EQ(t.texel(0, 0).r, -1.5f);
  drawOnce(t, min, Solid{glm::vec4(NAN)});
  EXPECT_EQ(t.texel(0, 0).r, -1.5f);  // Min(NaN, d) = d
  t.clearColor(glm::vec4(NAN));
  drawOnce(t, min, Solid{glm::vec4(1.0f)});
  EXPECT_TRUE(std::isnan(t.texel(0, 0).r));  // Min(s, NaN) = d = NaN
  t.clearColor(glm::vec4(0.0f));
  drawOnce(t, min, Solid{glm::vec4(-0.0f)});
  EXPECT_EQ(std::bit_cast<uint32_t>(t.texel(0, 0).r), 0u);  // min(-0, +0) = d = +0
  t.clearColor(glm::vec4(-0.0f));
  drawOnce(t, min, Solid{glm::vec4(0.0f)});
  EXPECT_EQ(std::bit_cast<uint32_t>(t.texel(0, 0).r), 0x80000000u);  // min(+0, -0) = -0
  // On UNORM8 bytes: the smaller byte.
  raster::ColorSurface u(8, 8, ColorFormat::RGBA8_UNORM);
  u.clear({200, 10, 128, 255});
  drawOnce(u, min, Solid{glm::vec4(100.0f / 255.0f, 20.0f / 255.0f, 128.0f / 255.0f, 0.0f)});
  EXPECT_EQ(u.row(0)[0], 100);
  EXPECT_EQ(u.row(0)[1], 10);
  EXPECT_EQ(u.row(0)[2], 128);
  EXPECT_EQ(u.row(0)[3], 0);
}

TEST(Blend, IntegerTargetsSaturateOrWrap) {
  const auto add = blendState(BlendOp::Add, BlendFactor::One, BlendFactor::One);
  raster::ColorSurface li(8, 8, ColorFormat::R16_SINT);
  li.clearInteger(32767);
  drawOnce(li, add, Solid{glm::vec4(0.0f), glm::ivec4(1)});
  EXPECT_EQ(li.texel(0, 0).r, 32767.0f);
  raster::PrecisionModel wrap = raster::referenceModel();
  wrap.integer_overflow = raster::IntegerOverflow::Wrap;
  drawOnce(li, add, Solid{glm::vec4(0.0f), glm::ivec4(1)}, wrap);
  EXPECT_EQ(li.texel(0, 0).r, -32768.0f);
  drawOnce(li, blendState(BlendOp::Subtract, BlendFactor::One, BlendFactor::One),
           Solid{glm::vec4(0.0f), glm::ivec4(-300)});
  EXPECT_EQ(li.texel(0, 0).r, 32468.0f);  // Subtract: src - dst = -300 - (-32768) = 32468
  // R8_SINT: [-128, 127], the same policies.
  raster::ColorSurface li8(8, 8, ColorFormat::R8_SINT);
  li8.clearInteger(-100);
  drawOnce(li8, add, Solid{glm::vec4(0.0f), glm::ivec4(-28)});
  EXPECT_EQ(li8.texel(0, 0).r, -128.0f);  // exactly the bottom
  drawOnce(li8, add, Solid{glm::vec4(0.0f), glm::ivec4(-1)});
  EXPECT_EQ(li8.texel(0, 0).r, -128.0f);  // saturated
  drawOnce(li8, add, Solid{glm::vec4(0.0f), glm::ivec4(-1)}, wrap);
  EXPECT_EQ(li8.texel(0, 0).r, 127.0f);  // wrapped
  li8.clearInteger(300);
  EXPECT_EQ(li8.texel(0, 0).r, 127.0f);  // a clear saturates to the range
  raster::ColorSurface u(8, 8, ColorFormat::R32_UINT);
  u.clearInteger(4294967295ll);
  drawOnce(u, add, Solid{glm::vec4(0.0f), glm::ivec4(1)}, wrap);
  EXPECT_EQ(u.texel(0, 0).r, 0.0f);
  // Factors other than One/Zero have no meaning on integers: refused at the draw.
  EXPECT_THROW(
      drawOnce(u, blendState(BlendOp::Add, BlendFactor::SrcAlpha, BlendFactor::One), Solid{}),
      raster::InvalidArgument);
}

// The destination texel (x, y) holds x in every channel; the program writes
// y / 255: with ZERO, SRC_COLOR the result is the product of the two.
struct RowValue {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    out.color[0] = glm::vec4(raster::floatFromUnorm(static_cast<uint32_t>(in.y), 8));
  }
};

int productMismatches(const raster::PrecisionModel& model, int* vs_reference_formula) {
  raster::ColorSurface t(256, 256);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      for (int c = 0; c < 4; ++c)
        t.row(y)[4 * x + c] = static_cast<uint8_t>(x);
  drawOnce(t, blendState(BlendOp::Add, BlendFactor::Zero, BlendFactor::SrcColor), RowValue{},
           model);
  int exact = 0, formula = 0;
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 256; ++x) {
      const int got = t.row(y)[4 * x];
      const int rounded = (x * y * 2 + 255) / 510;  // round(x y / 255), ties up (none occur)
      exact += got != rounded;
      // The model's own formula, evaluated independently here.
      int expect;
      if (model.unorm8_blend == raster::Unorm8Blend::Integer) {
        expect = raster::mulNorm8(static_cast<uint8_t>(x), static_cast<uint8_t>(y));
      } else {
        expect = static_cast<int>(raster::unormFromFloat(
            raster::floatFromUnorm(x, 8) * raster::floatFromUnorm(y, 8), 8, model.unorm_rounding));
      }
      formula += got != expect;
    }
  }
  *vs_reference_formula = formula;
  return exact;
}

TEST(Blend, All65536Unorm8ProductsUnderEachModel) {
  int formula = 0;
  // llvmpipe's integer multiply is off by one for exactly 24 pairs.
  EXPECT_EQ(productMismatches(raster::llvmpipeModel(), &formula), 24);
  EXPECT_EQ(formula, 0);
  // Float evaluation: the product of two correctly rounded quotients,
  // rounded again, lands on round(x y / 255) for every pair.
  EXPECT_EQ(productMismatches(raster::referenceModel(), &formula), 0);
  EXPECT_EQ(formula, 0);
  // +0.5 and truncate in float: also exact on every product of two UNORM8 values.
  EXPECT_EQ(productMismatches(raster::d3d11Model(), &formula), 0);
  EXPECT_EQ(formula, 0);
}

TEST(Blend, MulNorm8DiffersFromRoundingFor24Pairs) {
  int differ = 0;
  for (int a = 0; a < 256; ++a)
    for (int b = 0; b < 256; ++b)
      differ += raster::mulNorm8(static_cast<uint8_t>(a), static_cast<uint8_t>(b)) !=
                (a * b * 2 + 255) / 510;
  EXPECT_EQ(differ, 24);
  EXPECT_EQ(raster::mulNorm8(255, 255), 255);
  EXPECT_EQ(raster::mulNorm8(128, 255), 128);  // One is exact
}

// Every factor, once per format class, through the draw path against the
// scalar reference (blend.hpp + texel.hpp).
TEST(Blend, EveryFactorPerFormatClassMatchesTheScalarReference) {
  const BlendFactor factors[] = {BlendFactor::Zero,          BlendFactor::One,
                                 BlendFactor::SrcColor,      BlendFactor::OneMinusSrcColor,
                                 BlendFactor::DstColor,      BlendFactor::OneMinusDstColor,
                                 BlendFactor::SrcAlpha,      BlendFactor::OneMinusSrcAlpha,
                                 BlendFactor::DstAlpha,      BlendFactor::OneMinusDstAlpha,
                                 BlendFactor::ConstantColor, BlendFactor::OneMinusConstantColor};
  const ColorFormat formats[] = {
      ColorFormat::RGBA8_UNORM, ColorFormat::R8_UNORM, ColorFormat::R16_UNORM, ColorFormat::RGBA16F,
      ColorFormat::RG16F,       ColorFormat::R32F,     ColorFormat::RGBA32F};
  const glm::vec4 src(0.8f, 0.3f, 0.55f, 0.4f), dst_value(0.25f, 0.6f, 0.9f, 0.7f),
      k(0.1f, 0.2f, 0.3f, 0.45f);
  for (const auto& model :
       {raster::referenceModel(), raster::d3d11Model(), raster::llvmpipeModel()}) {
    for (ColorFormat f : formats) {
      for (BlendFactor sf : factors) {
        for (BlendOp op : {BlendOp::Add, BlendOp::ReverseSubtract}) {
          // Destination factor: OneMinusSrcAlpha, or One with sf = One (the additive fast path).
          const BlendFactor df = sf == BlendFactor::One && op == BlendOp::Add
                                     ? BlendFactor::One
                                     : BlendFactor::OneMinusSrcAlpha;
          const raster::FormatInfo fi = raster::formatInfo(f);
          // 16-bit integers have their own test (GallivmFormsFor...) and
          // llvmpipe's cross-check; this scalar reference is float.
          if (fi.bits == 16 && fi.kind == raster::ChannelKind::Unorm &&
              model.unorm16_blend == raster::Unorm16Blend::Integer) {
            continue;
          }
          raster::ColorSurface t(8, 8, f);
          t.clearColor(dst_value, model);
          const glm::vec4 dst = t.texel(0, 0);
          raster::PipelineState s = blendState(op, sf, df);
          s.blend_constant = {k.r, k.g, k.b, k.a};
          drawOnce(t, s, Solid{src}, model);
          // Reference.
          uint8_t expect[16] = {};
          if (fi.kind == raster::ChannelKind::Unorm && fi.bits == 8 &&
              model.unorm8_blend == raster::Unorm8Blend::Integer) {
            uint8_t s8[4], d8[4] = {0, 0, 0, 255}, k8[4];
            for (int c = 0; c < 4; ++c) {
              s8[c] = static_cast<uint8_t>(raster::unormFromFloat(src[c], 8, model.unorm_rounding));
              k8[c] = static_cast<uint8_t>(raster::unormFromFloat(k[c], 8, model.unorm_rounding));
            }
            for (int c = 0; c < fi.channels; ++c)
              d8[c] = static_cast<uint8_t>(std::lround(dst[c] * 255.0f));
            for (int c = 0; c < fi.channels; ++c) {
              expect[c] = raster::blendEquation8(op, s8[c], raster::blendFactor8(sf, c, s8, d8, k8),
                                                 d8[c], raster::blendFactor8(df, c, s8, d8, k8));
            }
          } else {
            const bool unorm = fi.kind == raster::ChannelKind::Unorm;
            const bool gallivm = !unorm && model.float_blend == raster::FloatBlend::Gallivm;
            // Without destination alpha gallivm takes its factors as constants.
            auto constant = [&](BlendFactor x) {
              if (!gallivm || fi.channels == 4) return x;
              if (x == BlendFactor::DstAlpha) return BlendFactor::One;
              return x == BlendFactor::OneMinusDstAlpha ? BlendFactor::Zero : x;
            };
            const BlendFactor gs = constant(sf), gd = constant(df);
            const raster::Denormals den = fi.kind == raster::ChannelKind::Half
                                              ? model.half_target_denormals
                                              : model.denormals;
            for (int c = 0; c < fi.channels; ++c) {
              const float sfv = raster::blendFactor(gs, c, src, dst, k),
                          dfv = raster::blendFactor(gd, c, src, dst, k);
              float r = gallivm ? raster::blendGallivm(op, gs, gd, src[c], sfv, dst[c], dfv, den,
                                                       fi.channels == 1)
                                : raster::blendEquation(op, src[c], sfv, dst[c], dfv, den);
              if (unorm) r = r < 0.0f ? 0.0f : (r > 1.0f ? 1.0f : r);
              raster::encodeChannel(f, expect, c, r, model);
            }
          }
          ASSERT_EQ(std::memcmp(t.row(2) + 2 * fi.bytes_per_pixel, expect, fi.bytes_per_pixel), 0)
              << fi.name << " factor " << static_cast<int>(sf) << " op " << static_cast<int>(op)
              << " model " << raster::describe(model);
        }
      }
    }
  }
}

struct Mrt {
  static constexpr raster::FragmentTraits traits{.color_targets = 3};
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<3>& out) const {
    out.color[0] = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
    out.color[1] = glm::vec4(1.5f);
    out.icolor[2] = glm::ivec4(-7);
  }
};

TEST(Blend, MultipleRenderTargetsEachWithItsFormatAndState) {
  raster::ColorSurface a(16, 16), b(16, 16, ColorFormat::RGBA32F), c(16, 16, ColorFormat::R16_SINT);
  a.clear({0, 0, 0, 0});
  b.clearColor(glm::vec4(1.0f));
  c.clearInteger(10);
  raster::Framebuffer fb;
  fb.color = {&a, &b, &c};
  raster::PipelineState s;
  s.color_write_mask[0] = 0x5;  // R and B only
  s.blend[1] = raster::BlendState::additive();
  s.blend[2] = s.blend[1];
  raster::Device d({.threads = 2});
  d.draw(fb, s, std::span<const glm::vec4>(kFullScreen), shaders::ClipPositionVertex{}, Mrt{});
  EXPECT_EQ(a.row(5)[20], 128);
  EXPECT_EQ(a.row(5)[21], 0);  // masked
  EXPECT_EQ(a.row(5)[22], 255);
  EXPECT_EQ(b.texel(5, 5), glm::vec4(2.5f));
  EXPECT_EQ(c.texel(5, 5).r, 3.0f);
}

}  // namespace

namespace {

// A plain write to RGBA16F (its own kernel) is each channel's halfFromFloat
// under the model's rounding: the hand-computed halves at the rounding
// edges, for both rules.
TEST(Blend, PlainRgba16fWritesRoundEachChannelByTheModelsRule) {
  struct Case {
    float v;
    uint16_t nearest_even, toward_zero;
  };
  const Case cases[] = {
      {1.0f, 0x3c00, 0x3c00},
      {-0.0f, 0x8000, 0x8000},
      {65520.0f, 0x7c00, 0x7bff},                           // the tie above 65504: even is infinity
      {0x1p-25f, 0x0000, 0x0000},                           // half the least denormal: tie to 0
      {0x1.8p-25f, 0x0001, 0x0000},                         // three quarters of it
      {1.0f + 0x1p-11f, 0x3c00, 0x3c00},                    // a tie between 1 and 1 + 2^-10
      {1.0f + 0x1.8p-11f, 0x3c01, 0x3c00},                  // above the tie
      {std::bit_cast<float>(0x7fc12345u), 0x7e09, 0x7e09},  // NaN: quiet, top payload
      {std::numeric_limits<float>::infinity(), 0x7c00, 0x7c00},
  };
  for (const raster::HalfRounding rounding :
       {raster::HalfRounding::NearestEven, raster::HalfRounding::TowardZeroSaturate}) {
    raster::PrecisionModel model = raster::referenceModel();
    model.half_rounding = rounding;
    raster::BlendProbe probe(ColorFormat::RGBA16F, 9, 1, model);
    for (int x = 0; x < 9; ++x) {
      const float v = cases[x].v;
      probe.blend(x, 0, glm::vec4(v, -v, 2.0f * v, 1.0f));
    }
    for (int x = 0; x < 9; ++x) {
      const Case& c = cases[x];
      uint16_t h[4];
      std::memcpy(h, probe.texelBytes(x, 0), 8);
      const uint16_t want =
          rounding == raster::HalfRounding::NearestEven ? c.nearest_even : c.toward_zero;
      EXPECT_EQ(h[0], want) << x;
      EXPECT_EQ(h[1], want ^ 0x8000) << x;  // -v
      EXPECT_EQ(h[2], raster::halfFromFloat(2.0f * c.v, rounding)) << x;
      EXPECT_EQ(h[3], 0x3c00) << x;
    }
  }
}

}  // namespace
