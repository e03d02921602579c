// Blending against Mesa's llvmpipe: random overlapping quads blended into
// RGBA8 (under the llvmpipe precision model every byte must equal
// llvmpipe's) and into RGBA32F with ONE/ONE (every float must equal). The
// reference model, which blends UNORM8 in float, differs from llvmpipe by one
// in some bytes of the SrcAlphaOver and ZeroOneMinusSrcColor cases (checked
// when the model was written; docs/precision.md, "Precision models").
#include <gtest/gtest.h>

#include <cstring>

#include "tests/support/osmesa_peer.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using raster::BlendFactor;
using raster::BlendOp;

// Overlapping axis-aligned quads of flat random colour. unit: colours are
// multiples of 1/255 (else any float in [0, 1], or [0, 4] for float targets).
testing_support::ColoredQuads randomQuads(uint64_t seed, int w, int h, int count, float max_value,
                                          bool unit) {
  testing_support::Pcg32 rng(seed);
  testing_support::ColoredQuads q;
  for (int i = 0; i < count; ++i) {
    const float x0 = rng.fixedCoord(0, 0.7f * w), y0 = rng.fixedCoord(0, 0.7f * h);
    const float x1 = x0 + rng.fixedCoord(4, 0.5f * w), y1 = y0 + rng.fixedCoord(4, 0.5f * h);
    glm::vec4 c;
    for (int k = 0; k < 4; ++k) {
      c[k] = unit ? static_cast<float>(rng.range(0, 255)) / 255.0f
                  : max_value * static_cast<float>(rng.next() >> 8) / 16777216.0f;
    }
    const uint32_t b = static_cast<uint32_t>(q.clip.size());
    for (glm::vec2 p :
         {glm::vec2(x0, y0), glm::vec2(x1, y0), glm::vec2(x1, y1), glm::vec2(x0, y1)}) {
      q.clip.push_back(testing_support::windowToClip(p, 0.0f, 1.0f, w, h));
      q.color.push_back(c);
    }
    q.indices.insert(q.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  }
  return q;
}

struct Mode {
  const char* name;
  BlendFactor src, dst;
};

class BlendRgba8 : public ::testing::TestWithParam<Mode> {};

TEST_P(BlendRgba8, EveryByteEqualsLlvmpipeUnderItsModel) {
  const int w = 128, h = 128;
  const Mode mode = GetParam();
  for (bool unit : {true, false}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const testing_support::ColoredQuads q = randomQuads(seed, w, h, 40, 1.0f, unit);
      raster::PipelineState s;
      s.blend[0] = {true, BlendOp::Add, BlendOp::Add, mode.src, mode.dst, mode.src, mode.dst};
      raster::ColorSurface ours(w, h);
      ours.clear({30, 60, 90, 120});
      raster::Device d({.threads = 2, .precision = raster::llvmpipeModel()});
      // Each quad is its own draw in both renderers.
      peer::OsMesaPeer gl(w, h);
      const uint8_t clear[4] = {30, 60, 90, 120};
      gl.clear(clear, 1.0f, 0);
      for (size_t i = 0; i < q.indices.size(); i += 6) {
        testing_support::ColoredQuads one;
        for (int k = 0; k < 4; ++k) {
          one.clip.push_back(q.clip[q.indices[i] + k]);
          one.color.push_back(q.color[q.indices[i] + k]);
        }
        one.indices = {0, 1, 2, 0, 2, 3};
        testing_support::drawColoredQuads(d, ours, s, one);
        gl.draw(s, one.clip, one.color, one.indices);
      }
      gl.finish();
      const std::vector<uint8_t> theirs = gl.readColor();
      size_t differ = 0;
      int first = -1;
      for (size_t i = 0; i < theirs.size(); ++i) {
        if (ours.bytes()[i] != theirs[i]) {
          if (first < 0) first = static_cast<int>(i);
          ++differ;
        }
      }
      EXPECT_EQ(differ, 0u) << mode.name << (unit ? " k/255 colours" : " float colours") << " seed "
                            << seed << ": first at byte " << first << " ours "
                            << (first >= 0 ? int(ours.bytes()[first]) : 0) << " llvmpipe "
                            << (first >= 0 ? int(theirs[first]) : 0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, BlendRgba8,
                         ::testing::Values(Mode{"SrcAlphaOver", BlendFactor::SrcAlpha,
                                                BlendFactor::OneMinusSrcAlpha},
                                           Mode{"Additive", BlendFactor::One, BlendFactor::One},
                                           Mode{"ZeroOneMinusSrcColor", BlendFactor::Zero,
                                                BlendFactor::OneMinusSrcColor}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(BlendRgba32f, AdditiveEqualsLlvmpipeBitForBit) {
  const int w = 128, h = 128;
  const testing_support::ColoredQuads q = randomQuads(9, w, h, 60, 4.0f, false);
  raster::PipelineState s;
  s.blend[0] = raster::BlendState::additive();
  raster::ColorSurface ours(w, h, raster::ColorFormat::RGBA32F);
  ours.clearColor(glm::vec4(0.0f));
  raster::Device d({.threads = 2, .precision = raster::llvmpipeModel()});
  testing_support::drawColoredQuads(d, ours, s, q);
  peer::OsMesaPeer gl(w, h);
  gl.useFloatTarget();
  const uint8_t zero[4] = {0, 0, 0, 0};
  gl.clear(zero, 1.0f, 0);
  gl.draw(s, q.clip, q.color, q.indices);
  gl.finish();
  const std::vector<float> theirs = gl.readColorFloat();
  ASSERT_EQ(theirs.size() * sizeof(float), ours.bytes().size());
  size_t differ = 0;
  for (size_t i = 0; i < theirs.size(); ++i) {
    float o;
    std::memcpy(&o, ours.bytes().data() + 4 * i, 4);
    differ += std::memcmp(&o, &theirs[i], 4) != 0;
  }
  EXPECT_EQ(differ, 0u);
}

}  // namespace
