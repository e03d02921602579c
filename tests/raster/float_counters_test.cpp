// Forest et al. 2008's packed float32 counters (packing.hpp's FloatCounters
// and FloatCounterModel) on the emulated blend unit: hand values at the
// edges of every layout (the slides' bases, the 266305 multiply, the 0x11 /
// 0x46 / -0x21 example, a carry, a borrow, the integers lost past 2^24),
// and a property test in which the integer model predicts every blend's
// float bit for bit and says exactly when the decoded counters leave the
// true ones.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "raster/blend_probe.hpp"
#include "shaders_cpp/packing.hpp"

namespace {

using shaders::FloatCounters;

// An R32F probe with additive blending, every texel at `start`.
struct AdditiveProbe {
  raster::BlendProbe probe{raster::ColorFormat::R32F, 4, 4};
  explicit AdditiveProbe(float start) {
    probe.surface().clearColor(glm::vec4(start));
    probe.setBlend(raster::BlendState::additive());
  }
};

TEST(FloatCounters, TheSlidesFourLayoutsSplit2To24Minus1Exactly) {
  const int bases[] = {256, 64, 16, 8};
  const int per_channel[] = {3, 4, 6, 8};
  for (int k = 0; k < 4; ++k) {
    const FloatCounters c = FloatCounters::ofBase(bases[k]);
    EXPECT_EQ(c.per_channel, per_channel[k]);
    EXPECT_EQ(c.base(), bases[k]);
    // (base - 1) (1 + base + ... + base^(n-1)) = base^n - 1 = 2^24 - 1.
    EXPECT_EQ(static_cast<double>(c.maxCounter()) * c.ones(), 16777215.0) << bases[k];
  }
  EXPECT_EQ(FloatCounters::ofBase(64).unit(0), 1.0f);
  EXPECT_EQ(FloatCounters::ofBase(64).unit(3), 262144.0f);  // 64^3
  EXPECT_EQ(FloatCounters::ofBase(256).unit(2), 65536.0f);
  EXPECT_EQ(FloatCounters::ofBase(64).ones(), 266305.0f);  // the slides' constant
  EXPECT_EQ(FloatCounters::ofBase(64).initial(3.0f), 798915.0f);
  EXPECT_EQ(FloatCounters::ofBase(32).per_channel, 0);  // not a layout of the slides
  EXPECT_EQ(FloatCounters::ofBase(8).increment(0b10000001u), 1.0f + 2097152.0f);  // 8^0 + 8^7
}

// counter() multiplies by the reciprocal powers of two where the rule is
// written with divisions: the same bits for every value, signs, zeros,
// subnormals, the inexact range past 2^24, infinities and NaN included.
TEST(FloatCounters, TheDecodeIsTheRuleWithItsDivisions) {
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> values = {
      0.0f,   -0.0f,   1.0f,    63.0f,   64.0f,       266305.0f,
      -1.0f,  -65.0f,  1e-45f,  -1e-40f, 16777215.0f, 16777216.0f,
      3.0e7f, 1.5e38f, -2.5e9f, inf,     -inf,        std::numeric_limits<float>::quiet_NaN()};
  for (const int base : {256, 64, 16, 8}) {
    const FloatCounters c = FloatCounters::ofBase(base);
    for (const float v : values) {
      for (int i = 0; i < c.per_channel; ++i) {
        const float q = std::floor(v / std::ldexp(1.0f, c.bits * i));
        const float want = q - static_cast<float>(base) * std::floor(q / static_cast<float>(base));
        const float got = c.counter(v, i);
        if (std::isnan(want)) {
          EXPECT_TRUE(std::isnan(got)) << base << " " << v << " " << i;
        } else {
          EXPECT_EQ(std::bit_cast<uint32_t>(got), std::bit_cast<uint32_t>(want))
              << "base " << base << " v " << v << " counter " << i;
        }
      }
    }
  }
  EXPECT_EQ(FloatCounters::ofBase(64).counter(266305.0f * 5.0f, 2), 5.0f);
  EXPECT_EQ(FloatCounters::ofBase(64).counter(-1.0f, 3), 63.0f);  // a borrow reads base - 1
}

// The slides' example: two 4-bit counters, V += 0x11, += 0x46, -= 0x21.
TEST(FloatCounters, TheSlidesExampleThroughTheBlendUnit) {
  const FloatCounters c{4, 2};
  AdditiveProbe channel(0.0f);
  channel.probe.blend(1, 1, glm::vec4(c.increment(0b11)));  // 0x11
  EXPECT_EQ(c.counter(channel.probe.texel(1, 1).r, 0), 1.0f);
  EXPECT_EQ(c.counter(channel.probe.texel(1, 1).r, 1), 1.0f);
  channel.probe.blend(1, 1, glm::vec4(6.0f * c.unit(0) + 4.0f * c.unit(1)));  // 0x46
  EXPECT_EQ(channel.probe.texel(1, 1).r, 0x57);
  EXPECT_EQ(c.counter(channel.probe.texel(1, 1).r, 0), 7.0f);
  EXPECT_EQ(c.counter(channel.probe.texel(1, 1).r, 1), 5.0f);
  channel.probe.blend(1, 1, glm::vec4(-(1.0f * c.unit(0) + 2.0f * c.unit(1))));  // -0x21
  EXPECT_EQ(c.counter(channel.probe.texel(1, 1).r, 0), 6.0f);
  EXPECT_EQ(c.counter(channel.probe.texel(1, 1).r, 1), 3.0f);
}

TEST(FloatCounters, ACounterPastItsBaseCarriesAndOneBelowZeroBorrows) {
  const FloatCounters c = FloatCounters::ofBase(8);
  AdditiveProbe channel(c.initial(7.0f));                   // every counter at 7
  channel.probe.blend(1, 1, glm::vec4(c.increment(0b1u)));  // counter 0 to 8
  const float carried = channel.probe.texel(1, 1).r;
  EXPECT_EQ(c.counter(carried, 0), 0.0f);  // 8 = 0 carry 1 ...
  EXPECT_EQ(c.counter(carried, 1), 0.0f);  // ... into 7, which carries on ...
  EXPECT_EQ(c.counter(carried, 7), 0.0f);  // ... to the last: 8^8 = 2^24
  EXPECT_EQ(carried, 16777216.0f);
  AdditiveProbe below(0.0f);
  below.probe.blend(1, 1, glm::vec4(-c.increment(0b100u)));  // counter 2 to -1
  const float borrowed = below.probe.texel(1, 1).r;
  EXPECT_EQ(borrowed, -64.0f);
  EXPECT_EQ(c.counter(borrowed, 0), 0.0f);
  EXPECT_EQ(c.counter(borrowed, 1), 0.0f);
  EXPECT_EQ(c.counter(borrowed, 2), 7.0f);  // -1 reads 7 here and in every counter above
  EXPECT_EQ(c.counter(borrowed, 7), 7.0f);
}

TEST(FloatCounters, PastTwoTo24TheChannelRoundsToNearestEven) {
  EXPECT_EQ(shaders::roundToFloat32(16777215), 16777215);
  EXPECT_EQ(shaders::roundToFloat32(16777217), 16777216);  // tie: the even significand
  EXPECT_EQ(shaders::roundToFloat32(16777219), 16777220);  // tie: 2^24 + 4 is the even one
  EXPECT_EQ(shaders::roundToFloat32(16777221), 16777220);
  EXPECT_EQ(shaders::roundToFloat32(-16777219), -16777220);
  EXPECT_EQ(shaders::roundToFloat32(33554435), 33554436);  // steps of 4 past 2^25
  AdditiveProbe channel(16777216.0f);
  channel.probe.blend(1, 1, glm::vec4(1.0f));
  EXPECT_EQ(channel.probe.texel(1, 1).r, 16777216.0f);  // the increment is lost
  AdditiveProbe odd(16777218.0f);
  odd.probe.blend(1, 1, glm::vec4(1.0f));
  EXPECT_EQ(odd.probe.texel(1, 1).r, 16777220.0f);  // and here rounds up by 1
}

TEST(FloatCounterModel, SaysWhichWayTheCountersWentWrong) {
  shaders::FloatCounterModel m(FloatCounters::ofBase(64), 63);
  EXPECT_TRUE(m.exact());
  m.add(0b1u, 1);  // counter 0 to 64: the carry runs through every counter, out of the channel
  EXPECT_TRUE(m.carried());
  EXPECT_FALSE(m.borrowed());
  EXPECT_FALSE(m.lostIntegers());  // 2^24 itself is exact
  EXPECT_EQ(m.value(), 16777216);
  EXPECT_EQ(m.decoded(0), 0);
  EXPECT_EQ(m.decoded(3), 0);
  EXPECT_FALSE(m.exact());
  shaders::FloatCounterModel top(FloatCounters::ofBase(64), 63);
  top.add(0b1000u, 1);  // counter 3 to 64: 2^24 - 1 + 64^3 = 17039359, odd past 2^24
  EXPECT_EQ(top.value(), 17039360);
  EXPECT_TRUE(top.lostIntegers());
  shaders::FloatCounterModel b(FloatCounters::ofBase(16), 0);
  b.add(0b10u, -1);
  EXPECT_TRUE(b.borrowed());
  EXPECT_EQ(b.decoded(1), 15);
  EXPECT_EQ(b.decoded(0), 0);
  b.add(0b10u, 1);  // back to zero: the borrow is repaid
  EXPECT_TRUE(b.exact());
}

// Random increments and decrements of random counter sets, from a random
// start, on every layout: the blend unit's float equals the model's value
// after every blend, every decoded counter equals the model's decode, and
// the decode equals the true counts exactly when the model says exact().
RC_GTEST_PROP(FloatCounterModel, PredictsEveryBlendOfThePackedChannel, ()) {
  const int bases[] = {256, 64, 16, 8};
  const FloatCounters layout = FloatCounters::ofBase(bases[*rc::gen::inRange(0, 4)]);
  const int start = *rc::gen::inRange(0, layout.base());
  const uint32_t all = (1u << layout.per_channel) - 1u;
  // Amounts up to 300 at once, so the base-256 layouts pass 2^24 in a step.
  const auto steps = *rc::gen::container<std::vector<std::pair<uint32_t, int>>>(
      rc::gen::pair(rc::gen::inRange<uint32_t>(1, all + 1), rc::gen::inRange(-300, 301)));
  AdditiveProbe channel(layout.initial(static_cast<float>(start)));
  shaders::FloatCounterModel model(layout, start);
  RC_ASSERT(static_cast<int64_t>(channel.probe.texel(1, 1).r) == model.value());
  for (const auto& [mask, amount] : steps) {
    channel.probe.blend(1, 1, glm::vec4(static_cast<float>(amount) * layout.increment(mask)));
    model.add(mask, amount);
    const float got = channel.probe.texel(1, 1).r;
    RC_ASSERT(static_cast<int64_t>(got) == model.value());
    bool all_equal = true;
    for (int i = 0; i < layout.per_channel; ++i) {
      RC_ASSERT(static_cast<int>(layout.counter(got, i)) == model.decoded(i));
      all_equal = all_equal && model.decoded(i) == model.count(i);
    }
    RC_ASSERT(all_equal == model.exact());
  }
}

}  // namespace
