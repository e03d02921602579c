// Packing schemes of the papers, as encoders and decoders that fragment
// programs and tests share, with their overflow behaviour reported:
// - CarryPacking (Assarsson et al. 2003, 4.3): a value split over `channels`
//   8-bit channels of an RGBA8 target, `data_bits` per channel (R the least
//   significant) and the 8 - data_bits above them absorbing the carries of
//   additive blending; a channel that reaches 255 has saturated and lost
//   counts. ssv03 encodes (its split table) and decodes (its resolve)
//   through it. CarryPacked12 is the paper's instance: 4 channels of 3 data
//   bits, a 12-bit value, 32 blends of the largest digit (7 * 32 = 224)
//   exact.
// - BaseKCounters (Forest et al. 2008): n counters in one float32 channel as
//   sum c_i k^i, incremented by additively blending k^i; exact while the
//   total stays below 2^24 and every counter below k (k^n <= 2^24: 256^3,
//   64^4, 16^6, 8^8); a counter reaching k carries into the next.
// - Fixed16Pair (Assarsson et al. 2003, 5.1): a value in [0, 1] written, not
//   blended, as 16-bit fixed point over two 8-bit channels (the paper's
//   overlap total in b and a).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/vec4.hpp>
#include <span>

#include "raster/blend_probe.hpp"

namespace shaders {

struct CarryPacking {
  int channels = 4;   // 1..4
  int data_bits = 3;  // 1..7; channels * data_bits <= 24 (float32's exact integers)
  int64_t maxValue() const { return (int64_t{1} << (channels * data_bits)) - 1; }
  // The digit of channel c of `value` (0 beyond the channels).
  int digit(int64_t value, int c) const {
    if (c >= channels) return 0;
    return static_cast<int>((value >> (data_bits * c)) & ((int64_t{1} << data_bits) - 1));
  }
  // The fragment colour that adds `value` (0..maxValue()): digit / 255 per
  // channel, exact under every UNORM rounding.
  glm::vec4 encode(int64_t value) const {
    glm::vec4 c;
    for (int i = 0; i < 4; ++i)
      c[i] = static_cast<float>(digit(value, i)) / 255.0f;
    return c;
  }
  // The accumulated total from the bytes: sum byte_i 2^(data_bits i), carries included.
  int64_t decode(const uint8_t* rgba) const {
    int64_t v = 0;
    for (int i = channels - 1; i >= 0; --i)
      v = v * (int64_t{1} << data_bits) + rgba[i];
    return v;
  }
  // The same from a fetched UNORM texel, in float as a fragment program
  // computes it (each byte recovered as nearbyint(255 t), exact below 2^24).
  float decode(const glm::vec4& unorm) const {
    float v = 0.0f;
    for (int i = channels - 1; i >= 0; --i)
      v = v * static_cast<float>(1 << data_bits) + std::nearbyint(unorm[i] * 255.0f);
    return v;
  }
  // The first saturated channel (255), or -1.
  int saturatedChannel(const uint8_t* rgba) const {
    for (int i = 0; i < channels; ++i) {
      if (rgba[i] == 255) return i;
    }
    return -1;
  }
};

struct CarryPacked12 {
  static constexpr int kDataBits = 3;
  static constexpr int kMaxValue = 4095;
  static constexpr CarryPacking kPacking{4, kDataBits};
  static glm::vec4 encode(int value) { return kPacking.encode(value); }
  static int64_t decode(const uint8_t* rgba) { return kPacking.decode(rgba); }
  static int saturatedChannel(const uint8_t* rgba) { return kPacking.saturatedChannel(rgba); }
};

// q = nearbyint(t * 65535) (t clamped to [0, 1] first), the high byte
// floor(q / 256) in one channel and q - 256 high in the other, each as
// byte / 255 so that every UNORM8 conversion stores the byte itself; decoded
// as (255 hi * 256 + 255 lo) / 65535 with each byte recovered by nearbyint.
// Every step is exact in float but the final division (one rounding).
struct Fixed16Pair {
  static constexpr float kScale = 65535.0f;
  // (high, low) as the fragment colour's two channels.
  static std::array<float, 2> encode(float t) {
    const float q = std::nearbyint(std::clamp(t, 0.0f, 1.0f) * kScale);
    const float high = std::floor(q / 256.0f);
    return {high / 255.0f, (q - 256.0f * high) / 255.0f};
  }
  static float decode(float high, float low) {
    return (std::nearbyint(high * 255.0f) * 256.0f + std::nearbyint(low * 255.0f)) / kScale;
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

// Adds the values one by one into pixel (x, y) of an RGBA8 probe with
// additive blending and reports the first blend after which the decoded
// total left the exact sum or a channel saturated.
inline OverflowReport accumulateCarryPacked(raster::BlendProbe& probe, int x, int y,
                                            const CarryPacking& packing,
                                            std::span<const int> values) {
  OverflowReport r;
  int64_t exact = packing.decode(probe.texelBytes(x, y));
  for (size_t n = 0; n < values.size(); ++n) {
    probe.blend(x, y, packing.encode(values[n]));
    exact += values[n];
    const uint8_t* p = probe.texelBytes(x, y);
    if (r.blend < 0 && (packing.saturatedChannel(p) >= 0 || packing.decode(p) != exact)) {
      r.blend = static_cast<int>(n);
      r.channel = packing.saturatedChannel(p);
    }
  }
  return r;
}

// The paper's 12-bit instance.
inline OverflowReport accumulateCarryPacked12(raster::BlendProbe& probe, int x, int y,
                                              std::span<const int> values) {
  return accumulateCarryPacked(probe, x, y, CarryPacked12::kPacking, values);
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
