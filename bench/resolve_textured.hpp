// frame/resolve_textured: a receiver pass sampling two textures: a
// perspective-correct texture coordinate over ShadeQuad, two 512 x 512
// RGBA8 textures (a light and an albedo) sampled bilinearly, clamped to edge,
// magnified 2x, their product written to RGBA8. Items are fragments. The
// pass lives apart from bench_raster.cpp so that bench/resolve_textured_once
// can run it under callgrind linked to raster alone: OpenImageIO's libhwy
// executes rdtscp as it loads, which valgrind 3.19 stops on (SIGILL).
#pragma once

#include <cstdint>
#include <vector>

#include "bench/shade_quad.hpp"
#include "raster/device.hpp"
#include "raster/fragment_lanes.hpp"
#include "raster/sample_lanes.hpp"
#include "raster/texture.hpp"

namespace bench {

constexpr int kResolveSize = 1024;  // the target, as bench_raster's kSize
constexpr int kTextureSize = 512;

// The texels of texture `seed` (0: the light, 1: the albedo), RGBA8 rows.
inline std::vector<uint8_t> resolveTexels(int seed) {
  std::vector<uint8_t> t(static_cast<size_t>(kTextureSize) * kTextureSize * 4);
  for (size_t i = 0; i < t.size(); ++i)
    t[i] = static_cast<uint8_t>((i * (37 + 2 * seed) + (i >> 11) * 11 + seed * 101) % 256);
  return t;
}

struct ResolveTextured {
  static constexpr raster::FragmentTraits traits{.varyings = 8, .color_targets = 1};
  const raster::Texture* light = nullptr;
  const raster::Texture* albedo = nullptr;
  void operator()(const raster::FragmentInput<8>& in, raster::FragmentOutput<1>& out) const {
    const raster::SamplerState bilinear{raster::Filter::Bilinear};
    const float s = in.varyings[6], t = in.varyings[7];
    out.color[0] = raster::sample(*light, bilinear, *in.model, s, t) *
                   raster::sample(*albedo, bilinear, *in.model, s, t);
  }
  // The row form: each lane the product above (sampleLanes gives sample()'s
  // bits; the two textures of one size share their taps).
  void operator()(const raster::FragmentLanes<8>& in, raster::FragmentLanesOutput<1>& out) const {
    const raster::SamplerState bilinear{raster::Filter::Bilinear};
    const raster::simd::f8 s = in.varyings[6], t = in.varyings[7];
    const raster::Texture* const textures[2] = {light, albedo};
    raster::TexelLanes c[2];
    raster::sampleLanes(textures, bilinear, *in.model, s, t, in.mask, c);
    const raster::TexelLanes &l = c[0], &a = c[1];
    out.color[0] = {l.r * a.r, l.g * a.g, l.b * a.b, l.a * a.a};
  }
};

// The two textures, the target and the program, drawn by draw().
class ResolveTexturedPass {
 public:
  ResolveTexturedPass();
  void draw(raster::Device& d);
  bool drew() const;  // the target's middle row is not all zero
  const raster::ColorSurface& target() const { return out_; }

 private:
  ShadeQuad quad_;
  std::vector<raster::ColorSurface> textures_;
  raster::Texture light_, albedo_;
  raster::ColorSurface out_{kResolveSize, kResolveSize, raster::ColorFormat::RGBA8_UNORM};
};

}  // namespace bench
