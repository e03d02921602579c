// The 8-bit UNORM decode of convert.hpp in eight lanes without the division
// the scalar rule is written with: each lane gives the rule's bits
// (tests/raster/unorm8_lanes_test.cpp checks every byte). The encode stays
// the double product of blend_target.cpp: a float form exact by an fma
// correction measured 3-8% slower there (bench/README.md, session 18).
#pragma once

#include "raster/simd.hpp"

namespace raster {

// floatFromUnorm(byte, 8) (UnormDecode::Divide), the correctly rounded
// byte / 255, as fl(byte hi + fl(byte lo)) with hi + lo = 1/255 to 48 bits:
// the exact quotient of a byte other than 0 and 255 lies at least 2^-33
// (relative) from a rounding midpoint (1/255's bits repeat every 8, so no 25
// bits after the 24th are all zero or all one) and the fused sum is within
// 2^-46 of it, so its one rounding is the quotient's.
inline simd::f8 unorm8DecodeLanes(simd::f8 byte) {
  constexpr float kHi = 1.0f / 255.0f;
  constexpr auto kLo = static_cast<float>(1.0 / 255.0 - static_cast<double>(kHi));
  return simd::fma(byte, simd::splat<simd::f8>(kHi), byte * simd::splat<simd::f8>(kLo));
}

}  // namespace raster
