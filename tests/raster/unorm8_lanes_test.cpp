// The vector RGBA8 decode (raster/unorm8_lanes.hpp) against the scalar rule
// of convert.hpp, for every byte.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "raster/convert.hpp"
#include "raster/unorm8_lanes.hpp"

namespace {

using raster::simd::f8;

TEST(Unorm8Lanes, DecodeIsTheQuotientForEveryByte) {
  for (int b0 = 0; b0 < 256; b0 += 8) {
    f8 bytes;
    for (int k = 0; k < 8; ++k)
      bytes[k] = static_cast<float>(b0 + k);
    const f8 got = raster::unorm8DecodeLanes(bytes);
    for (int k = 0; k < 8; ++k) {
      const float want = raster::floatFromUnorm(static_cast<uint32_t>(b0 + k), 8);
      ASSERT_EQ(std::bit_cast<uint32_t>(got[k]), std::bit_cast<uint32_t>(want)) << b0 + k;
    }
  }
}

}  // namespace
