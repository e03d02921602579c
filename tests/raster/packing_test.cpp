// The packing schemes on the emulated blend units: carry-packed RGBA8 (2003)
// and base-k float32 counters (2008), exact within their limits, and the
// overflow each reports at the first blend past them.
#include <gtest/gtest.h>

#include <array>

#include <vector>

#include "shaders_cpp/packing.hpp"

namespace {

TEST(CarryPacked12, EncodesDigitsAndSums32MaximalValuesExactly) {
  EXPECT_EQ(shaders::CarryPacked12::encode(2475),
            glm::vec4(3.0f, 5.0f, 6.0f, 4.0f) / 255.0f);  // octal 4653
  for (const auto& model :
       {raster::referenceModel(), raster::d3d11Model(), raster::llvmpipeModel()}) {
    raster::BlendProbe probe(raster::ColorFormat::RGBA8_UNORM, 8, 8, model);
    probe.surface().clear({0, 0, 0, 0});
    probe.setBlend(raster::BlendState::additive());
    const std::vector<int> values(32, 4095);  // every digit 7, 32 times: 224 per channel
    const shaders::OverflowReport r = shaders::accumulateCarryPacked12(probe, 3, 5, values);
    EXPECT_FALSE(r.overflowed()) << raster::describe(model);
    EXPECT_EQ(shaders::CarryPacked12::decode(probe.texelBytes(3, 5)), 32 * 4095);
    EXPECT_EQ(probe.texelBytes(3, 5)[0], 224);
  }
}

TEST(CarryPacked12, ReportsTheFirstSaturatedChannel) {
  raster::BlendProbe probe(raster::ColorFormat::RGBA8_UNORM, 8, 8, raster::llvmpipeModel());
  probe.surface().clear({0, 0, 0, 0});
  probe.setBlend(raster::BlendState::additive());
  // 0x007: digit 7 in R only. 36 blends reach 252, the 37th saturates at 255 (259 lost 4).
  const std::vector<int> values(40, 7);
  const shaders::OverflowReport r = shaders::accumulateCarryPacked12(probe, 0, 0, values);
  EXPECT_EQ(r.blend, 36);
  EXPECT_EQ(r.channel, 0);
}

// The general scheme ssv03 runs (its split table encodes through digit(),
// its resolve decodes through decode()): hand values at the edges of two
// layouts the technique offers, 1 x 6 data bits (its older scheme) and
// 2 x 4.
TEST(CarryPacking, DigitsDecodeAndOverflowForEveryLayout) {
  const shaders::CarryPacking older{1, 6}, two{2, 4};
  EXPECT_EQ(older.maxValue(), 63);
  EXPECT_EQ(two.maxValue(), 255);
  EXPECT_EQ(older.encode(45), glm::vec4(45.0f, 0.0f, 0.0f, 0.0f) / 255.0f);
  EXPECT_EQ(two.encode(0xAB), glm::vec4(11.0f, 10.0f, 0.0f, 0.0f) / 255.0f);
  EXPECT_EQ(two.digit(0xAB, 2), 0);              // beyond the channels
  const uint8_t carried[4] = {200, 3, 9, 9};     // R past its 4 data bits: a carry not yet moved
  EXPECT_EQ(two.decode(carried), 3 * 16 + 200);  // G and the rest ignored beyond 2 channels
  EXPECT_EQ(older.decode(carried), 200);
  EXPECT_EQ(two.decode(glm::vec4(200.0f, 3.0f, 9.0f, 9.0f) / 255.0f), 248.0f);  // the float path
  EXPECT_EQ(two.saturatedChannel(carried), -1);
  const uint8_t full[4] = {12, 255, 0, 0};
  EXPECT_EQ(two.saturatedChannel(full), 1);
  // CarryPacked12 is the 4 x 3 instance, byte for byte.
  for (int v : {0, 7, 2475, 4095})
    EXPECT_EQ(shaders::CarryPacked12::encode(v), (shaders::CarryPacking{4, 3}.encode(v)));
  // 2 x 4: digit 15 in R, 17 blends reach 255 (flagged at the 17th, index 16).
  raster::BlendProbe probe(raster::ColorFormat::RGBA8_UNORM, 4, 4, raster::llvmpipeModel());
  probe.surface().clear({0, 0, 0, 0});
  probe.setBlend(raster::BlendState::additive());
  const std::vector<int> fifteen(20, 15);
  const shaders::OverflowReport r = shaders::accumulateCarryPacked(probe, 1, 1, two, fifteen);
  EXPECT_EQ(r.blend, 16);
  EXPECT_EQ(r.channel, 0);
}

// The overlap total's 16 bits over b and a (ssv03's overlap=approximate):
// hand values at the ends, the tie and the clamps; every code survives the
// trip through an RGBA8 target under every precision model.
TEST(Fixed16Pair, EncodesSixteenBitsOverTwoBytesAndDecodesEveryCodeBack) {
  using shaders::Fixed16Pair;
  using Pair = std::array<float, 2>;
  EXPECT_EQ(Fixed16Pair::encode(0.0f), (Pair{0.0f, 0.0f}));
  EXPECT_EQ(Fixed16Pair::encode(1.0f), (Pair{1.0f, 1.0f}));          // 65535 = 255 * 256 + 255
  EXPECT_EQ(Fixed16Pair::encode(0.5f), (Pair{128 / 255.0f, 0.0f}));  // 32767.5 ties to 32768
  EXPECT_EQ(Fixed16Pair::encode(257.0f / 65535.0f), (Pair{1 / 255.0f, 1 / 255.0f}));
  EXPECT_EQ(Fixed16Pair::encode(-0.25f), (Pair{0.0f, 0.0f}));  // clamped
  EXPECT_EQ(Fixed16Pair::encode(1.5f), (Pair{1.0f, 1.0f}));
  EXPECT_EQ(Fixed16Pair::decode(128 / 255.0f, 0.0f), 32768.0f / 65535.0f);
  EXPECT_EQ(Fixed16Pair::decode(1.0f, 1.0f), 1.0f);
  for (const char* name : {"reference", "d3d11", "llvmpipe"}) {
    raster::BlendProbe probe(raster::ColorFormat::RGBA8_UNORM, 1, 1, *raster::presetModel(name));
    int wrong = 0;
    for (int q = 0; q <= 65535; ++q) {
      const float t = static_cast<float>(q) / 65535.0f;
      const Pair ba = Fixed16Pair::encode(t);
      probe.blend(0, 0, glm::vec4(0.0f, 0.0f, ba[0], ba[1]));  // no blending: the write
      const uint8_t* bytes = probe.texelBytes(0, 0);
      wrong += bytes[2] * 256 + bytes[3] != q;
      const glm::vec4 texel = probe.texel(0, 0);
      wrong += Fixed16Pair::decode(texel.b, texel.a) != t;
    }
    EXPECT_EQ(wrong, 0) << name;
  }
}

TEST(BaseKCounters, FourBase64CountersStayExactToFullScale) {
  raster::BlendProbe probe(raster::ColorFormat::R32F, 8, 8);
  probe.surface().clearColor(glm::vec4(0.0f));
  probe.setBlend(raster::BlendState::additive());
  std::vector<int> seq;
  for (int k = 0; k < 4; ++k)
    for (int n = 0; n < 63; ++n)
      seq.push_back(k);
  EXPECT_FALSE((shaders::accumulateBaseK<64, 4>(probe, 2, 2, seq).overflowed()));
  EXPECT_EQ(probe.texel(2, 2).r, 16777215.0f);  // 2^24 - 1
  EXPECT_EQ((shaders::BaseKCounters<64, 4>::decode(probe.texel(2, 2).r)),
            (std::array<int, 4>{63, 63, 63, 63}));
}

TEST(BaseKCounters, ReportsTheCounterThatCarriedAndWhen) {
  raster::BlendProbe probe(raster::ColorFormat::R32F, 8, 8);
  probe.surface().clearColor(glm::vec4(0.0f));
  probe.setBlend(raster::BlendState::additive());
  // Base 16, 6 counters: the 16th increment of counter 2 carries into counter 3.
  std::vector<int> seq(20, 2);
  const shaders::OverflowReport r = shaders::accumulateBaseK<16, 6>(probe, 0, 0, seq);
  EXPECT_EQ(r.blend, 15);
  EXPECT_EQ(r.channel, 2);
}

struct Half {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<1>& out) const {
    out.color[0] = glm::vec4(0.5f, 0.25f, 0.125f, 1.0f);
  }
};

TEST(BlendProbe, MatchesADrawThroughThePipeline) {
  raster::BlendProbe a(raster::ColorFormat::RGBA16F, 16, 16),
      b(raster::ColorFormat::RGBA16F, 16, 16);
  a.surface().clearColor(glm::vec4(1.0f));
  b.surface().clearColor(glm::vec4(1.0f));
  a.setBlend(raster::BlendState::additive());
  b.setBlend(raster::BlendState::additive());
  a.drawRect(2, 3, 10, 9, Half{});
  for (int y = 3; y < 9; ++y)
    for (int x = 2; x < 10; ++x)
      b.blend(x, y, glm::vec4(0.5f, 0.25f, 0.125f, 1.0f));
  EXPECT_EQ(std::vector<uint8_t>(a.surface().bytes().begin(), a.surface().bytes().end()),
            std::vector<uint8_t>(b.surface().bytes().begin(), b.surface().bytes().end()));
  EXPECT_EQ(a.texel(2, 3), glm::vec4(1.5f, 1.25f, 1.125f, 2.0f));
  EXPECT_EQ(a.texel(1, 3), glm::vec4(1.0f));
  EXPECT_THROW(a.blend(16, 0, glm::vec4(0.0f)), raster::InvalidArgument);
}

}  // namespace
