// Snapping of window coordinates to 16.8 fixed point (docs/precision.md,
// "Snapping"). The scaling by 2^8 is exact; the one rounding is
// round-to-nearest-even, the IEEE default mode, which penumbra never changes.
#pragma once

#include <cmath>
#include <cstdint>

#include "raster/limits.hpp"

namespace raster {

inline int64_t snapToFixed(float window_coord) {
  return static_cast<int64_t>(std::nearbyint(window_coord * static_cast<float>(kSubPixelOne)));
}

// Fixed-point position of the centre of pixel i: 256 i + 128.
inline int64_t pixelCenterFixed(int i) {
  return int64_t{i} * kSubPixelOne + kSubPixelHalf;
}

}  // namespace raster
