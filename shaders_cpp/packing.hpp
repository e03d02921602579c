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
// - FloatCounters (Forest et al. 2008): n counters in one float32 channel as
//   sum c_i k^i, incremented by additively blending k^i; exact while the
//   total stays below 2^24 and every counter in [0, k) (k^n <= 2^24: 256^3,
//   64^4, 16^6, 8^8); a counter reaching k carries into the next, one below
//   0 borrows. FloatCounterModel predicts both and the 2^24 rounding in
//   integers; BaseKCounters is the fixed-layout form. dcs08 encodes and
//   decodes through it.
// - Fixed16Pair (Assarsson et al. 2003, 5.1): a value in [0, 1] written, not
//   blended, as 16-bit fixed point over two 8-bit channels (the paper's
//   overlap total in b and a).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <glm/vec4.hpp>
#include <span>
#include <vector>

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

// Forest et al. 2008's packing as the fragment programs run it: counters
// of `bits` bits, `per_channel` of them in one float32 channel as
// sum c_i 2^(bits i) (counter 0 least significant). The slides' four
// layouts split 2^24 - 1 exactly: 255 (1 + 256 + 256^2), 63 (1 + 64 + ... +
// 64^3), 15 (1 + 16 + ... + 16^5), 7 (1 + 8 + ... + 8^7). Every value a
// program writes and every decode step is exact in float; what goes wrong
// is the arithmetic the blend unit does: a counter past base - 1 carries
// into its neighbour, one below zero borrows from it, and a channel whose
// magnitude passes 2^24 loses integers to round-to-nearest-even
// (FloatCounterModel predicts each, in integers).
struct FloatCounters {
  int bits = 6;         // per counter: 3, 4, 6 or 8 (base 2^bits)
  int per_channel = 4;  // bits * per_channel <= 24
  // The slides' layout of a base (256, 64, 16 or 8); per_channel 0 for any other.
  static constexpr FloatCounters ofBase(int base) {
    switch (base) {
      case 256:
        return {8, 3};
      case 64:
        return {6, 4};
      case 16:
        return {4, 6};
      case 8:
        return {3, 8};
      default:
        return {0, 0};
    }
  }
  int base() const { return 1 << bits; }
  int maxCounter() const { return base() - 1; }
  // base^i: the value that adds one to counter i, 2^(bits i) built from its
  // exponent bits (bits i <= 21, a normal float). std::ldexp, the same value
  // through libm's scalbnf, was 12% of a dcs08 frame (bench/README.md).
  float unit(int i) const {
    return std::bit_cast<float>(static_cast<uint32_t>(127 + bits * i) << 23);
  }
  // sum of base^i over the counters of `mask` (bit i: counter i), exact.
  float increment(uint32_t mask) const {
    float v = 0.0f;
    for (int i = 0; i < per_channel; ++i)
      if ((mask >> i) & 1u) v += unit(i);
    return v;
  }
  // sum of base^i over every counter (the slides' 266305 for base 64).
  float ones() const { return increment((1u << per_channel) - 1u); }
  // Every counter at k: the slides' one multiply k * ones(), exact for
  // k <= base - 1 (a larger k carries, as the blend would).
  float initial(float k) const { return k * ones(); }
  // Counter i of channel value v as a program decodes it:
  // floor(v / base^i) - base floor(v / base^(i + 1)), exact in float (the
  // divisions are by powers of two); a negative v decodes as its borrows
  // left it (-1 reads base - 1 in every counter).
  // The divisions are multiplications by 2^-(bits i) and 2^-bits: a power of
  // two's reciprocal is exact, so each product is the correctly rounded
  // quotient itself, at a multiply's cost (a division per counter was the
  // larger part of dcs08's visibility pass).
  float counter(float v, int i) const {
    const float q = std::floor(v * inverseUnit(i));
    return q - static_cast<float>(base()) * std::floor(q * inverseUnit(1));
  }
  // 2^-(bits i), from its exponent bits.
  float inverseUnit(int i) const {
    return std::bit_cast<float>(static_cast<uint32_t>(127 - bits * i) << 23);
  }
};

// The round-to-nearest-even of integer x to float32's 24 significant bits,
// in integers: what an IEEE float32 addition of two integer-valued floats
// returns for their exact sum x (|x| < 2^62).
inline int64_t roundToFloat32(int64_t x) {
  const uint64_t mag = x < 0 ? uint64_t(0) - static_cast<uint64_t>(x) : static_cast<uint64_t>(x);
  int shift = 0;
  while ((mag >> shift) >= (uint64_t{1} << 24))
    ++shift;
  if (shift == 0) return x;
  const uint64_t step = uint64_t{1} << shift, rest = mag & (step - 1);
  uint64_t r = mag - rest;
  if (rest > step / 2 || (rest == step / 2 && ((r >> shift) & 1u))) r += step;
  return x < 0 ? -static_cast<int64_t>(r) : static_cast<int64_t>(r);
}

// An integer model of one packed channel under additive float32 blending:
// the true count of every counter beside the channel's value as the blend
// unit leaves it (each sum rounded by roundToFloat32), so a test can say in
// advance when and how the decoded counters leave the true ones.
class FloatCounterModel {
 public:
  explicit FloatCounterModel(FloatCounters layout, int start = 0)
      : layout_(layout), counts_(static_cast<size_t>(layout.per_channel), start) {
    value_ = roundToFloat32(static_cast<int64_t>(start) * onesInteger());
  }
  // One blend adding `amount` to each counter of `mask`: the fragment's
  // value float(amount) * increment(mask), itself rounded to float32 when it
  // passes 2^24, added to the channel and rounded again.
  void add(uint32_t mask, int amount) {
    int64_t units = 0;
    for (int i = 0; i < layout_.per_channel; ++i) {
      if ((mask >> i) & 1u) {
        counts_[static_cast<size_t>(i)] += amount;
        units += int64_t{1} << (layout_.bits * i);
      }
    }
    const int64_t delta = roundToFloat32(static_cast<int64_t>(amount) * units);
    const int64_t exact = value_ + delta;
    if (roundToFloat32(exact) != exact || delta != static_cast<int64_t>(amount) * units)
      rounded_ = true;
    value_ = roundToFloat32(exact);
  }
  int64_t value() const { return value_; }  // the channel, as the float holds it
  int count(int i) const { return counts_[static_cast<size_t>(i)]; }
  // Counter i as decoded from the channel (FloatCounters::counter in integers).
  int decoded(int i) const {
    const int64_t q = floorDiv(value_, int64_t{1} << (layout_.bits * i));
    return static_cast<int>(q - layout_.base() * floorDiv(q, layout_.base()));
  }
  bool carried() const {  // some counter is past base - 1 now
    for (int c : counts_)
      if (c > layout_.maxCounter()) return true;
    return false;
  }
  bool borrowed() const {  // some counter is below zero now
    for (int c : counts_)
      if (c < 0) return true;
    return false;
  }
  // The channel no longer holds the exact packed sum (a sum passed 2^24 and
  // was rounded, and has not come back by chance).
  bool lostIntegers() const { return value_ != exactPacked(); }
  bool everRounded() const { return rounded_; }
  // Whether every decoded counter equals its true count: exactly when no
  // counter is out of range and no integer was lost.
  bool exact() const { return !carried() && !borrowed() && !lostIntegers(); }

 private:
  static int64_t floorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
  int64_t onesInteger() const {
    int64_t o = 0;
    for (int i = 0; i < layout_.per_channel; ++i)
      o += int64_t{1} << (layout_.bits * i);
    return o;
  }
  int64_t exactPacked() const {
    int64_t v = 0;
    for (int i = 0; i < layout_.per_channel; ++i)
      v += static_cast<int64_t>(counts_[static_cast<size_t>(i)]) << (layout_.bits * i);
    return v;
  }
  FloatCounters layout_;
  std::vector<int> counts_;
  int64_t value_ = 0;
  bool rounded_ = false;
};

// The fixed-layout form (base K, N counters a channel) of FloatCounters.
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
