// Depth and stencil arithmetic: depth format conversion, compare functions and
// stencil operations, each one small exact function (docs/precision.md,
// "Depth" and "Stencil"). Depth values travel as a 32-bit "key" whose unsigned
// order is the depth order: the D24 integer itself, or the bits of a
// non-negative D32F float. Hierarchical depth and the per-pixel tests both use it.
#pragma once

#include <bit>
#include <cstdint>
#include <type_traits>

#include "raster/limits.hpp"
#include "raster/simd.hpp"
#include "raster/state.hpp"

namespace raster {

enum class DepthFormat : uint8_t { D24_UNORM_S8_UINT, D32_FLOAT_S8_UINT };

// Window depth z in [0, 1] (already clamped, +0 for zero) to a D24 value:
// floor(z * (2^24 - 1) + 0.5) (D3D11 FLOAT -> UNORM, 3.2.3.6). The product of a
// float (24-bit significand) and 2^24 - 1 is exact in a double, so is + 0.5,
// so the rule is evaluated without rounding.
inline uint32_t depth24FromFloat(float z) {
  // NOLINTNEXTLINE(bugprone-incorrect-roundings): "+0.5 and truncate" is the rule itself
  return static_cast<uint32_t>(static_cast<double>(z) * double{kDepth24Max} + 0.5);
}

// The same rule for eight depths at once, in float (docs/precision.md,
// "D24 in float"): with x = z 2^24 (exact), z (2^24 - 1) + 1/2 = x - z + 1/2,
// whose floor is x - 1 for z > 1/2 (x is then an integer and 0 < z - 1/2 <
// 1/2), and otherwise ceil(x - 1/2), because z is below the spacing 2^-k of
// x's fraction there and so moves x - z + 1/2 across no integer that x + 1/2
// rounded half down does not; x - 1/2 is exact for x >= 1/2 and rounds into
// [-1/2, 0] below. Every float of [0, 1] gives depth24FromFloat's value
// (Depth24.FloatFormIsTheRuleOnEveryFloat checks every one).
inline simd::u8 depth24FromFloat(simd::f8 z) {
  using namespace simd;
  const f8 x = z * 16777216.0f;
  const f8 d = select(z > 0.5f, x - 1.0f, simd::ceil(x - 0.5f));
  return reinterpret_cast<u8>(__builtin_convertvector(d, i8));
}

// D24 value to float: d / (2^24 - 1), correctly rounded (one division).
inline float floatFromDepth24(uint32_t d) {
  return static_cast<float>(static_cast<double>(d) / double{kDepth24Max});
}

// Eight keys of a format decoded as depthFromKey decodes each: D24 by the
// same double division, rounded once to float (cvtpd2ps rounds to nearest,
// as the cast does); D32_FLOAT keys are the floats' bits.
inline simd::f8 depthsFromKeys(DepthFormat f, simd::u8 keys) {
  using namespace simd;
  if (f != DepthFormat::D24_UNORM_S8_UINT) return reinterpret_cast<f8>(keys);
  const i8 k = reinterpret_cast<i8>(keys);  // below 2^24: exact as int32 and double
  const d4 den = splat<d4>(double{kDepth24Max});
  const d4 lo = __builtin_convertvector(i4{k[0], k[1], k[2], k[3]}, d4) / den;
  const d4 hi = __builtin_convertvector(i4{k[4], k[5], k[6], k[7]}, d4) / den;
  return join(__builtin_convertvector(lo, f4), __builtin_convertvector(hi, f4));
}

inline uint32_t depthKey(DepthFormat f, float z) {
  return f == DepthFormat::D24_UNORM_S8_UINT ? depth24FromFloat(z) : std::bit_cast<uint32_t>(z);
}

inline float depthFromKey(DepthFormat f, uint32_t key) {
  return f == DepthFormat::D24_UNORM_S8_UINT ? floatFromDepth24(key) : std::bit_cast<float>(key);
}

// Clamp to [lo, hi] with NaN -> lo and -0 -> +0, so keys stay ordered.
inline float clampDepth(float z, float lo, float hi) {
  if (!(z > lo)) return lo + 0.0f;  // also catches NaN
  return z < hi ? z : hi;
}

// "fragment FUNC stored": e.g. Less passes when the incoming value is smaller.
// T is uint32_t (bool result) or a vector of unsigned lanes (all ones where
// it holds), so the per-sample and the block tests share one rule.
template <class T>
auto compareAs(CompareFunc f, T incoming, T stored) -> decltype(incoming < stored) {
  using Result = decltype(incoming < stored);
  switch (f) {
    case CompareFunc::Never:
      return Result{};
    case CompareFunc::Less:
      return incoming < stored;
    case CompareFunc::Equal:
      return incoming == stored;
    case CompareFunc::LessEqual:
      return incoming <= stored;
    case CompareFunc::Greater:
      return incoming > stored;
    case CompareFunc::NotEqual:
      return incoming != stored;
    case CompareFunc::GreaterEqual:
      return incoming >= stored;
    case CompareFunc::Always:
      if constexpr (std::is_same_v<Result, bool>) {
        return true;
      } else {
        return ~Result{};
      }
  }
  return Result{};
}
inline bool compare(CompareFunc f, uint32_t incoming, uint32_t stored) {
  return compareAs(f, incoming, stored);
}

// GL stencil test: (ref & mask) FUNC (stored & mask).
inline bool stencilTest(const StencilFaceState& s, uint8_t stored) {
  return compare(s.func, uint32_t{s.ref} & s.read_mask, uint32_t{stored} & s.read_mask);
}

// Applies op, then the write mask: new = (stored & ~mask) | (op(stored) & mask).
inline uint8_t applyStencilOp(StencilOp op, uint8_t stored, uint8_t ref, uint8_t write_mask) {
  uint8_t v = stored;
  switch (op) {
    case StencilOp::Keep:
      return stored;
    case StencilOp::Zero:
      v = 0;
      break;
    case StencilOp::Replace:
      v = ref;
      break;
    case StencilOp::IncrSat:
      v = stored == 0xff ? 0xff : static_cast<uint8_t>(stored + 1);
      break;
    case StencilOp::DecrSat:
      v = stored == 0 ? 0 : static_cast<uint8_t>(stored - 1);
      break;
    case StencilOp::Invert:
      v = static_cast<uint8_t>(~stored);
      break;
    case StencilOp::IncrWrap:
      v = static_cast<uint8_t>(stored + 1);
      break;
    case StencilOp::DecrWrap:
      v = static_cast<uint8_t>(stored - 1);
      break;
  }
  return static_cast<uint8_t>((stored & ~write_mask) | (v & write_mask));
}

}  // namespace raster
