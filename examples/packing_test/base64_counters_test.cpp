// Four base-64 counters packed in one float32 channel (the scheme of Forest
// et al. 2008: 2^24 - 1 = 63 (64^0 + 64^1 + 64^2 + 64^3), so every total fits
// the float's 24-bit significand), incremented by additive blending on
// penumbra's emulated GPU. A shader programmer's check, written against the
// installed package only.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "raster/blend_probe.hpp"
#include "raster/device.hpp"
#include "shaders_cpp/packing.hpp"

namespace {

// Adds `value` to every fragment's red channel.
struct AddValue {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  float value = 0.0f;
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<1>& out) const {
    out.color[0] = glm::vec4(value, 0.0f, 0.0f, 0.0f);
  }
};

struct ClipVertex {
  raster::VertexOutput<0> operator()(const glm::vec4& p) const { return {p, {}}; }
};

class PackedCounters {
 public:
  PackedCounters() : target_(4, 4, raster::ColorFormat::R32F), device_({.threads = 1}) {
    target_.clearColor(glm::vec4(0.0f));
    fb_.color[0] = &target_;
    state_.blend[0] = raster::BlendState::additive();
  }
  void increment(int counter) {
    const std::vector<glm::vec4> quad = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1},
                                         {-1, -1, 0, 1}, {1, 1, 0, 1},  {-1, 1, 0, 1}};
    device_.draw(fb_, state_, std::span<const glm::vec4>(quad), ClipVertex{},
                 AddValue{std::ldexp(1.0f, 6 * counter)});
  }
  std::array<int, 4> decode() const {
    const auto v = static_cast<uint32_t>(target_.texel(1, 2).r);
    return {int(v & 63u), int((v >> 6) & 63u), int((v >> 12) & 63u), int((v >> 18) & 63u)};
  }

 private:
  raster::ColorSurface target_;
  raster::Device device_;
  raster::Framebuffer fb_;
  raster::PipelineState state_;
};

TEST(Base64Counters, EachCounterCountsTo63Exactly) {
  PackedCounters c;
  for (int k = 0; k < 4; ++k)
    for (int n = 0; n < 63 - 10 * k; ++n)
      c.increment(k);
  EXPECT_EQ(c.decode(), (std::array<int, 4>{63, 53, 43, 33}));
}

TEST(Base64Counters, The64thIncrementCarriesIntoTheNextCounter) {
  PackedCounters c;
  for (int n = 0; n < 64; ++n)
    c.increment(1);
  EXPECT_EQ(c.decode(), (std::array<int, 4>{0, 0, 1, 0}));  // counter 1 overflowed into counter 2
}

TEST(Base64Counters, FullScaleStaysExactInFloat32) {
  PackedCounters c;
  for (int k = 0; k < 4; ++k)
    for (int n = 0; n < 63; ++n)
      c.increment(k);
  EXPECT_EQ(c.decode(), (std::array<int, 4>{63, 63, 63, 63}));  // 2^24 - 1, the largest exact total
}

// The same scheme through penumbra's ready encoder and its overflow report.
TEST(Base64Counters, ReadyEncoderReportsTheCarry) {
  raster::BlendProbe probe(raster::ColorFormat::R32F, 4, 4);
  probe.surface().clearColor(glm::vec4(0.0f));
  probe.setBlend(raster::BlendState::additive());
  const std::vector<int> increments(70, 3);  // counter 3 overflows at its 64th increment
  const shaders::OverflowReport r = shaders::accumulateBaseK<64, 4>(probe, 1, 1, increments);
  EXPECT_EQ(r.blend, 63);
  EXPECT_EQ(r.channel, 3);
}

}  // namespace
