// Format conversions, one small exact function each (docs/precision.md,
// "Conversions"): FLOAT <-> UNORM under the model's rounding, FLOAT -> SNORM
// (D3D11 3.2.3.4), FLOAT <-> half with round-to-nearest-even or
// round-toward-zero with overflow to the largest finite value (D3D11 3.2.2),
// and the flush of float32 denormals to signed zero (D3D11 3.1.3).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "raster/precision_model.hpp"

namespace raster {

// Denormal -> zero of the same sign, when the model flushes.
inline float applyDenormals(float v, Denormals d) {
  if (d == Denormals::FlushToZero && v != 0.0f && std::fabs(v) < 0x1p-126f)
    return std::copysign(0.0f, v);
  return v;
}

// FLOAT -> n-bit UNORM (n <= 16). v is clamped to [0, 1] (NaN -> 0), then
// AddHalfTruncate (D3D11 3.2.3.6, as its reference evaluates it, in float32):
//   trunc(fl(fl(v * (2^n - 1)) + 0.5)), which rounds up some values just
//   below k + 1/2 because the float product or sum rounds up;
// NearestEven: the exact product v (2^n - 1) (exact in a double) rounded to
//   the nearest integer, ties to even (the only tie is v = 1/2);
// Gallivm (llvmpipe's lp_build_conv, two rules by width): 8 bits,
//   fl(v 255) rounded to the nearest integer, ties to even (minps, mulps,
//   cvtps2dq): a product within half a float ulp of k + 1/2 becomes that
//   tie (fl((k + 1/2) / 255) x 255 for 127 of the 255 k), so it goes to
//   even; 16 bits, lp_build_clamped_float_to_unsigned_norm's magic number:
//   the low 16 bits of fl(fl(v (65535/65536)) + 128), i.e. fl(v 65535/65536)
//   times 2^16 rounded to nearest even (0.3 -> 0x4ccc, not 0x4ccd).
inline uint32_t unormFromFloat(float v, int bits, UnormRounding r) {
  const uint32_t max = (1u << bits) - 1u;
  if (!(v > 0.0f)) return 0;
  if (v >= 1.0f) return max;
  if (r == UnormRounding::AddHalfTruncate) {
    const float x = v * static_cast<float>(max);
    // NOLINTNEXTLINE(bugprone-incorrect-roundings): "+0.5 and truncate" is the rule itself
    return static_cast<uint32_t>(x + 0.5f);
  }
  if (r == UnormRounding::Gallivm && bits == 16) {
    const float t = v * (65535.0f / 65536.0f) + 128.0f;  // two roundings, as the JIT's
    return std::bit_cast<uint32_t>(t) & 0xffffu;
  }
  if (r == UnormRounding::Gallivm)
    return static_cast<uint32_t>(std::nearbyint(v * static_cast<float>(max)));
  return static_cast<uint32_t>(std::nearbyint(static_cast<double>(v) * static_cast<double>(max)));
}

// UNORM -> FLOAT: i / (2^n - 1), one correctly rounded float division.
inline float floatFromUnorm(uint32_t i, int bits) {
  return static_cast<float>(i) / static_cast<float>((1u << bits) - 1u);
}

// UNORM -> FLOAT under a decode rule: Divide as above; TimesReciprocal
// fl(i x fl(1 / (2^n - 1))), one ulp off the quotient for some i (198 / 255:
// 0.776470661 against 0.776470602).
inline float floatFromUnorm(uint32_t i, int bits, UnormDecode d) {
  if (d == UnormDecode::Divide) return floatFromUnorm(i, bits);
  return static_cast<float>(i) * (1.0f / static_cast<float>((1u << bits) - 1u));
}

// FLOAT -> n-bit SNORM (D3D11 3.2.3.4): clamp to [-1, 1] (NaN -> 0), scale
// by 2^(n-1) - 1 exactly, then round half away from zero.
inline int32_t snormFromFloat(float v, int bits) {
  const double scale = static_cast<double>((1 << (bits - 1)) - 1);
  if (std::isnan(v)) return 0;
  const double c = static_cast<double>(v < -1.0f ? -1.0f : (v > 1.0f ? 1.0f : v)) * scale;
  return static_cast<int32_t>(c >= 0.0 ? c + 0.5 : c - 0.5);
}

// half -> float, exact (every half is a float).
inline float floatFromHalf(uint16_t h) {
  const uint32_t sign = static_cast<uint32_t>(h & 0x8000u) << 16;
  const uint32_t exp = (h >> 10) & 0x1fu, man = h & 0x3ffu;
  if (exp == 0x1f) return std::bit_cast<float>(sign | 0x7f800000u | (man << 13));  // inf, NaN
  if (exp == 0) {  // zero or denormal: man * 2^-24, exact
    const float v = static_cast<float>(man) * 0x1p-24f;
    return sign ? -v : v;
  }
  return std::bit_cast<float>(sign | ((exp + 112u) << 23) | (man << 13));
}

// float -> half. NaN stays NaN (quiet, payload's top bits kept), infinities
// stay infinite. NearestEven: IEEE rounding, overflow to infinity.
// TowardZeroSaturate: truncation, finite overflow to +-65504.
inline uint16_t halfFromFloat(float f, HalfRounding r) {
  const uint32_t b = std::bit_cast<uint32_t>(f);
  const uint16_t sign = static_cast<uint16_t>((b >> 16) & 0x8000u);
  const uint32_t abs = b & 0x7fffffffu;
  if (abs > 0x7f800000u) return static_cast<uint16_t>(sign | 0x7e00u | ((abs >> 13) & 0x3ffu));
  if (abs == 0x7f800000u) return static_cast<uint16_t>(sign | 0x7c00u);
  const bool rtz = r == HalfRounding::TowardZeroSaturate;
  // Largest half is 65504 = 0x477fe000 as a float; beyond it, rounding may overflow.
  if (abs >= 0x47800000u) return static_cast<uint16_t>(sign | (rtz ? 0x7bffu : 0x7c00u));
  uint32_t mantissa, shift;
  int32_t exponent = static_cast<int32_t>(abs >> 23) - 127 + 15;
  if (exponent >= 1) {  // normal half
    mantissa = (abs & 0x7fffffu) | (static_cast<uint32_t>(exponent) << 23);
    shift = 13;
  } else {                            // denormal half (or zero): value = m * 2^-24
    if (exponent < -10) return sign;  // below 2^-25, half the smallest denormal: 0 in both modes
    mantissa = (abs & 0x7fffffu) | 0x800000u;
    shift = static_cast<uint32_t>(14 - exponent);  // 13 + (1 - exponent)
  }
  uint32_t h = mantissa >> shift;
  if (!rtz) {
    const uint32_t rem = mantissa & ((1u << shift) - 1u), half = 1u << (shift - 1);
    if (rem > half || (rem == half && (h & 1u))) ++h;  // may carry into the exponent: correct
  }
  if (rtz && h >= 0x7c00u) h = 0x7bffu;
  return static_cast<uint16_t>(sign | h);
}

// An integer result into [lo, hi]: saturate, or wrap modulo hi - lo + 1.
inline int64_t integerOverflow(int64_t v, int64_t lo, int64_t hi, IntegerOverflow policy) {
  if (policy == IntegerOverflow::Saturate) return v < lo ? lo : (v > hi ? hi : v);
  const int64_t span = hi - lo + 1;
  int64_t r = (v - lo) % span;
  if (r < 0) r += span;
  return r + lo;
}

}  // namespace raster
