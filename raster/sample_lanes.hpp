// The row form of sample(): eight lanes' texture coordinates filtered at once
// (a fragment program's row form, fragment_lanes.hpp), each lane the bits
// sample() gives for its coordinates. 2D and rectangle textures, nearest and
// WeightedSum bilinear filtering, FixedPoint8 on RGBA8, clamp-to-edge and
// repeat, are computed lane by lane in vectors: the fixed-point coordinate by
// the double rule of subtexelCoordinate, the taps by integer compares, RGBA8,
// R32F and RGBA32F texels gathered and decoded in vectors (FixedPoint8's
// bytes lerped in 16-bit lanes first), every other format fetched one texel
// at a time. What the vector form does not cover (1D and cube textures, the
// FusedLerp filter, FixedPoint8 on R8, depth textures, coordinates beyond
// 2^18 texels, NaN or infinite ones) is sampled lane by lane by sample().
// Several textures sampled at one coordinate (a receiver reading a light and
// an albedo, a G-buffer's planes) share the coordinate's taps and weights
// among those of one kind and size.
#pragma once

#include <span>

#include "raster/simd.hpp"
#include "raster/texture.hpp"

namespace raster {

// The channels have no initializer, so that a program's result array costs
// no zeroing before sampleLanes writes it (TexelLanes{} is all zeros).
struct TexelLanes {
  simd::f8 r, g, b, a;       // lane k: sample() at (s[k], t[k]); lanes outside the mask 0
  bool per_lane = false;     // sample() ran lane by lane (the vector form did not apply)
  bool shared_taps = false;  // the taps of an earlier texture of the same call were reused
};

// Lanes outside `mask` may hold anything (NaN included); they address no memory.
TexelLanes sampleLanes(const Texture& tex, const SamplerState& sampler, const PrecisionModel& model,
                       simd::f8 s, simd::f8 t, unsigned mask);

// out[i] = sampleLanes(*textures[i], ...), bit for bit (no texture null,
// out.size() == textures.size()); a texture of the kind and size of the
// last one whose taps were computed in vectors reuses them.
void sampleLanes(std::span<const Texture* const> textures, const SamplerState& sampler,
                 const PrecisionModel& model, simd::f8 s, simd::f8 t, unsigned mask,
                 std::span<TexelLanes> out);

}  // namespace raster
