// The row form of sample(): eight lanes' texture coordinates filtered at once
// (a fragment program's row form, fragment_lanes.hpp), each lane the bits
// sample() gives for its coordinates. 2D and rectangle textures, nearest and
// WeightedSum bilinear filtering, clamp-to-edge and repeat, are computed lane
// by lane in vectors: the fixed-point coordinate by the double rule of
// subtexelCoordinate, the taps by integer compares, RGBA8, R32F and RGBA32F
// texels gathered and decoded in vectors, every other format fetched one
// texel at a time. What the vector form does not cover (1D and cube textures,
// the FixedPoint8 and FusedLerp filters, depth textures, coordinates beyond
// 2^18 texels, NaN or infinite ones) is sampled lane by lane by sample().
#pragma once

#include "raster/simd.hpp"
#include "raster/texture.hpp"

namespace raster {

struct TexelLanes {
  simd::f8 r{}, g{}, b{}, a{};  // lane k: sample() at (s[k], t[k]); lanes outside the mask 0
  bool per_lane = false;        // sample() ran lane by lane (the vector form did not apply)
};

// Lanes outside `mask` may hold anything (NaN included); they address no memory.
TexelLanes sampleLanes(const Texture& tex, const SamplerState& sampler, const PrecisionModel& model,
                       simd::f8 s, simd::f8 t, unsigned mask);

}  // namespace raster
