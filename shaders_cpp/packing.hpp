// Packing schemes of the papers, as encoders and decoders that fragment
// programs and tests share, with their overflow behaviour reported:
// - CarryPacked12 (Assarsson et al. 2003, 4.3): a 12-bit value split over the
//   four 8-bit channels of an RGBA8 target, 3 data bits per channel (R the
//   least significant) and 5 bits above them to absorb the carries of
//   additive blending: up to 32 blends of the largest digit (7 * 32 = 224)
//   stay exact; a channel that reaches 255 has saturated and lost counts.
// - BaseKCounters (Forest et al. 2008): n counters in one float32 channel as
//   sum c_i k^i, incremented by additively blending k^i; exact while the
//   total stays below 2^24 and every counter below k (k^n <= 2^24: 256^3,
//   64^4, 16^6, 8^8); a counter reaching k carries into the next.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec4.hpp>
#include <span>

#include "raster/blend_probe.hpp"

namespace shaders {

struct CarryPacked12 {
  static constexpr int kDataBits = 3;
  static constexpr int kMaxValue = 4095;
  // The fragment colour that adds `value` (0..4095): digit c / 255 per channel,
  // exact under every UNORM rounding.
  static glm::vec4 encode(int value) {
    glm::vec4 c;
    for (int i = 0; i < 4; ++i)
      c[i] = static_cast<float>((value >> (kDataBits * i)) & 7) / 255.0f;
    return c;
  }
  // The accumulated total: sum of channel_i * 8^i (carries included).
  static int64_t decode(const uint8_t* rgba) {
    int64_t v = 0;
    for (int i = 3; i >= 0; --i)
      v = v * 8 + rgba[i];
    return v;
  }
  // The first saturated channel (255), or -1.
  static int saturatedChannel(const uint8_t* rgba) {
    for (int i = 0; i < 4; ++i) {
      if (rgba[i] == 255) return i;
    }
    return -1;
  }
};

template <int K, int N>
struct BaseKCounters {
  static_assert(K >= 2 && N >= 1, "base and count must be positive");
  static constexpr double power(int i) { return i == 0 ? 1.0 : K * power(i - 1); }
  static_assert(power(N) <= 16777216.0, "k^n must not exceed 2^24 (float32's exact integers)");
  // The value a fragment blends to add one to counter i.
  static float increment(int i) { return static_cast<float>(power(i)); }
  static std::array<int, N> decode(float packed) {
    std::array<int, N> c{};
    auto v = static_cast<uint32_t>(packed);
    for (int i = 0; i < N; ++i) {
      c[i] = static_cast<int>(v % K);
      v /= K;
    }
    return c;
  }
};

// Where a sequence of blends first went wrong: the blend (0-based) after
// which the decoded target first disagreed with the exact integer model (or
// a carry channel saturated), and the channel or counter concerned; -1, -1
// when every blend stayed exact.
struct OverflowReport {
  int blend = -1;
  int channel = -1;
  bool overflowed() const { return blend >= 0; }
};

// Adds the 12-bit values one by one into pixel (x, y) of an RGBA8 probe with
// additive blending and reports the first saturation.
inline OverflowReport accumulateCarryPacked12(raster::BlendProbe& probe, int x, int y,
                                              std::span<const int> values) {
  OverflowReport r;
  int64_t exact = CarryPacked12::decode(probe.texelBytes(x, y));
  for (size_t n = 0; n < values.size(); ++n) {
    probe.blend(x, y, CarryPacked12::encode(values[n]));
    exact += values[n];
    const uint8_t* p = probe.texelBytes(x, y);
    if (r.blend < 0 &&
        (CarryPacked12::saturatedChannel(p) >= 0 || CarryPacked12::decode(p) != exact)) {
      r.blend = static_cast<int>(n);
      r.channel = CarryPacked12::saturatedChannel(p);
    }
  }
  return r;
}

// Increments counters (indices into 0..N-1) one by one into pixel (x, y) of an
// R32F/RGBA32F probe (red channel) with additive blending; reports the first
// counter whose decoded value left the exact count.
template <int K, int N>
OverflowReport accumulateBaseK(raster::BlendProbe& probe, int x, int y,
                               std::span<const int> counters) {
  using Scheme = BaseKCounters<K, N>;
  OverflowReport r;
  std::array<int64_t, N> exact{};
  const std::array<int, N> start = Scheme::decode(probe.texel(x, y).r);
  for (int i = 0; i < N; ++i)
    exact[i] = start[i];
  for (size_t n = 0; n < counters.size(); ++n) {
    probe.blend(x, y, glm::vec4(Scheme::increment(counters[n]), 0.0f, 0.0f, 0.0f));
    ++exact[counters[n]];
    const std::array<int, N> got = Scheme::decode(probe.texel(x, y).r);
    for (int i = 0; i < N && r.blend < 0; ++i) {
      if (got[i] != exact[i]) r.blend = static_cast<int>(n), r.channel = i;
    }
  }
  return r;
}

}  // namespace shaders
