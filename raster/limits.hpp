// Limits and fixed-point formats of the emulated GPU, in one place.
// Every other file takes its sizes from here; each constant carries the
// arithmetic that shows why the integer paths built on it cannot overflow.
#pragma once

#include <cstdint>

namespace raster {

// Window x,y are snapped to 16.8 fixed point: 8 sub-pixel bits.
inline constexpr int kSubPixelBits = 8;
inline constexpr int64_t kSubPixelOne = int64_t{1} << kSubPixelBits;  // 256
inline constexpr int64_t kSubPixelHalf = kSubPixelOne / 2;            // pixel centre offset

// Largest surface side. Surfaces are at most 8192 x 8192 (64 Mi pixels).
inline constexpr int kMaxSurfaceSize = 8192;

// The guard band: after clipping, window x,y lie in [-kGuardBandPixels,
// kGuardBandPixels]. Snapped, |x| <= 2^15 * 2^8 = 2^23 units (+1 for rounding
// of the clipped vertex, absorbed by the margin below).
inline constexpr int kGuardBandPixels = 1 << 15;
inline constexpr int64_t kMaxFixedCoord = int64_t{kGuardBandPixels} << kSubPixelBits;  // 2^23

// Edge function E(p) = a*px + b*py + c with a, b = differences of two snapped
// coordinates: |a|,|b| <= 2^24. Sample points lie inside the surface, so
// |px|,|py| <= 2^13 * 2^8 = 2^21, and |c| = |a*x0 + b*y0| <= 2 * 2^24 * 2^23 =
// 2^48. Hence |E| <= 2 * 2^24 * 2^21 + 2^48 < 2^49, far inside int64 and
// exactly representable in a double (53 bits), which the barycentric
// division relies on. Twice the triangle area is bounded the same way:
// |area2| <= 2 * 2^24 * 2^24 = 2^49.
inline constexpr int kEdgeFunctionBits = 49;

// Tiles are square, a power of two from 8 to 256 pixels, made of 8x8 blocks.
inline constexpr int kBlockSize = 8;
inline constexpr int kBlockShift = 3;
inline constexpr int kMinTileSize = 8;
inline constexpr int kMaxTileSize = 256;
inline constexpr int kDefaultTileSize = 64;

// Multiple render targets, as D3D10+ and GL 3 allow.
inline constexpr int kMaxColorTargets = 8;

// Varyings (float scalars) a vertex functor may hand to a fragment functor.
inline constexpr int kMaxVaryings = 32;

// A clipped triangle has at most 3 + (number of clip planes) vertices.
inline constexpr int kNumClipPlanes = 7;  // near, far, 4 guard-band sides, w > 0
inline constexpr int kMaxClippedVertices = 3 + kNumClipPlanes;

// D24 depth: unsigned normalized 24-bit.
inline constexpr uint32_t kDepth24Max = (1u << 24) - 1;

}  // namespace raster
