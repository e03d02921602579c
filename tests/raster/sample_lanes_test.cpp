// The row form of sampling (raster/sample_lanes.hpp): every lane is the bits
// sample() gives for its coordinates, for every format, filter, wrap mode
// and precision model, at the rounding ties of the fixed-point coordinate;
// the vector form runs where it is meant to, and what it does not cover
// goes lane by lane.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "raster/convert.hpp"
#include "raster/sample_lanes.hpp"
#include "raster/texture.hpp"

namespace {

using raster::ColorFormat;
using raster::Filter;
using raster::SamplerState;
using raster::TexelLanes;
using raster::Wrap;
using raster::simd::f8;

raster::ColorSurface randomSurface(ColorFormat format, int w, int h, uint32_t seed) {
  raster::ColorSurface s(w, h, format);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-2.0f, 2.0f);
  for (int y = 0; y < h; ++y) {
    uint8_t* row = s.row(y);
    if (format == ColorFormat::R32F || format == ColorFormat::RGBA32F) {
      for (int i = 0; i < s.pitch() / 4; ++i) {
        const float v = value(rng);
        std::memcpy(row + 4 * i, &v, 4);
      }
    } else {
      for (int i = 0; i < s.pitch(); ++i)
        row[i] = static_cast<uint8_t>(rng() >> 24);
    }
  }
  return s;
}

// The reference model with 8-bit UNORM textures filtered in bytes
// (FixedPoint8), every other format's values in float (WeightedSum).
raster::PrecisionModel referenceFilteringBytes() {
  raster::PrecisionModel m = raster::referenceModel();
  m.unorm8_filter = raster::Unorm8Filter::FixedPoint8;
  return m;
}

// Lane k of the row form against sample(): the same bits (NaN: both NaN).
void expectLanesAreSample(const raster::Texture& tex, const SamplerState& sm,
                          const raster::PrecisionModel& m, const f8& s, const f8& t, unsigned mask,
                          const TexelLanes& r, const std::string& where) {
  for (int k = 0; k < 8; ++k) {
    const float got[4] = {r.r[k], r.g[k], r.b[k], r.a[k]};
    if ((mask >> k & 1u) == 0) {
      for (float g : got)
        ASSERT_EQ(std::bit_cast<uint32_t>(g), 0u) << where << " lane " << k << " (not live)";
      continue;
    }
    const glm::vec4 want = raster::sample(tex, sm, m, s[k], t[k]);
    for (int c = 0; c < 4; ++c) {
      if (std::isnan(want[c]) && std::isnan(got[c])) continue;
      ASSERT_EQ(std::bit_cast<uint32_t>(got[c]), std::bit_cast<uint32_t>(want[c]))
          << where << " lane " << k << " channel " << c << " at (" << s[k] << ", " << t[k] << ")";
    }
  }
}

TEST(SampleLanes, EveryLaneIsSampleForEveryFormatFilterWrapAndModel) {
  const ColorFormat formats[] = {ColorFormat::RGBA8_UNORM, ColorFormat::R8_UNORM,
                                 ColorFormat::R16_UNORM,   ColorFormat::R32F,
                                 ColorFormat::RGBA32F,     ColorFormat::RGBA16F};
  raster::PrecisionModel coarse = raster::referenceModel();
  coarse.subtexel_bits = 0;
  raster::PrecisionModel fine = raster::referenceModel();
  fine.subtexel_bits = 12;
  raster::PrecisionModel reciprocal = raster::referenceModel();
  reciprocal.unorm_decode = raster::UnormDecode::TimesReciprocal;
  // Bytes filtered at 8 sub-texel bits, every other format's values at 0.
  raster::PrecisionModel coarse_bytes = coarse;
  coarse_bytes.unorm8_filter = raster::Unorm8Filter::FixedPoint8;
  const raster::PrecisionModel models[] = {
      raster::referenceModel(), raster::llvmpipeModel(), coarse, fine, reciprocal, coarse_bytes};
  std::mt19937 rng(19);
  std::uniform_real_distribution<float> coord(-0.75f, 1.75f);
  std::uniform_int_distribution<unsigned> masks(1, 255);
  int vector_calls = 0;
  for (const ColorFormat format : formats) {
    const raster::ColorSurface surface =
        randomSurface(format, 13, 7, static_cast<uint32_t>(format));
    for (const bool rect : {false, true}) {
      const raster::Texture tex =
          rect ? raster::Texture::rectangle(surface) : raster::Texture::tex2D(surface);
      for (const Filter filter : {Filter::Nearest, Filter::Bilinear}) {
        for (const Wrap wrap : {Wrap::ClampToEdge, Wrap::Repeat}) {
          const SamplerState sm{filter, wrap, rect ? Wrap::ClampToEdge : wrap};
          for (const raster::PrecisionModel& m : models) {
            for (int round = 0; round < 40; ++round) {
              f8 s, t;
              for (int k = 0; k < 8; ++k) {
                s[k] = coord(rng) * (rect ? 13.0f : 1.0f);
                t[k] = coord(rng) * (rect ? 7.0f : 1.0f);
              }
              const unsigned mask = round % 2 == 0 ? 0xffu : masks(rng);
              const TexelLanes r = raster::sampleLanes(tex, sm, m, s, t, mask);
              vector_calls += r.per_lane ? 0 : 1;
              expectLanesAreSample(
                  tex, sm, m, s, t, mask, r,
                  std::string(raster::formatInfo(format).name) + (rect ? " rectangle" : " 2D"));
            }
          }
        }
      }
    }
  }
  // Nearest runs in vectors under every model. Bilinear runs in vectors
  // under the four WeightedSum models that filter values; under llvmpipe's
  // on RGBA8 alone (FixedPoint8 in bytes; FusedLerp goes lane by lane);
  // under coarse_bytes on every format but R8 (whose bytes go lane by lane).
  const int per_format = 2 * 2 * 40;  // kinds x wraps x rounds
  const int rounds = 6 * per_format;
  EXPECT_EQ(vector_calls, rounds * 6 + rounds * 4 + per_format + 5 * per_format);
}

// One row of R32F texels 0, 1: bilinear gives texel 1's weight.
raster::ColorSurface rampSurface() {
  raster::ColorSurface surface(2, 1, ColorFormat::R32F);
  const float texels[2] = {0.0f, 1.0f};
  std::memcpy(surface.row(0), texels, 8);
  return surface;
}

// A rectangle of R32F texels 0, 1 (one row): u - 1/2 is the weight of
// texel 1 before rounding to 8 bits, so the ties of nearbyint are exact.
TEST(SampleLanes, TheFixedPointCoordinateRoundsTiesToEvenAsSampleDoes) {
  const raster::ColorSurface surface = rampSurface();
  const raster::Texture tex = raster::Texture::rectangle(surface);
  const SamplerState lin{Filter::Bilinear};
  const raster::PrecisionModel m = raster::referenceModel();
  // (u - 1/2) 256 = 0.5, 1.5, 2.5, 3.5, 254.5, 2.4999, 2.5001, 0.
  f8 s = {0.5f + 0.5f / 256,   0.5f + 1.5f / 256,    0.5f + 2.5f / 256,    0.5f + 3.5f / 256,
          0.5f + 254.5f / 256, 0.5f + 2.4999f / 256, 0.5f + 2.5001f / 256, 0.5f};
  const f8 t = raster::simd::splat<f8>(0.5f);
  const TexelLanes r = raster::sampleLanes(tex, lin, m, s, t, 0xffu);
  ASSERT_FALSE(r.per_lane);
  const float want[8] = {0.0f, 2.0f, 2.0f, 4.0f, 254.0f, 2.0f, 3.0f, 0.0f};
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(r.r[k], want[k] / 256.0f) << "lane " << k;
    EXPECT_EQ(r.r[k], raster::sample(tex, lin, m, s[k], t[k]).r) << "lane " << k;
  }
}

// FixedPoint8's lerps in the vector form's wrapping 16-bit lanes, by hand
// (lerp8(w, p, q) = p + ((w (q - p) + 128) >> 8), x then y) on a 2 x 2
// rectangle whose channels step by +-255, where w (q - p) reaches +-65025,
// outside int16: lerp8(255, 0, 255) = 65153 >> 8 = 254, lerp8(255, 255, 0)
// = 255 + (-64897 >> 8) = 1, lerp8(255, 200, 0) = 200 - 199 = 1; with
// wv = 255 the second lerp8(255, 254, 13) = 254 + (-61327 >> 8) = 14.
TEST(SampleLanes, TheByteFilterLerpsAsTextureDoesAtTheLargestSteps) {
  raster::ColorSurface surface(2, 2);
  const uint8_t texels[2][2][4] = {{{0, 255, 10, 200}, {255, 0, 13, 0}},
                                   {{10, 13, 255, 0}, {13, 0, 0, 255}}};
  for (int j = 0; j < 2; ++j)
    std::memcpy(surface.row(j), texels[j], 8);
  const raster::Texture tex = raster::Texture::rectangle(surface);
  const SamplerState lin{Filter::Bilinear};
  // (u - 1/2) 256 is the weight exactly: wu, wv = (255, 0), (255, 255),
  // (0, 255), (128, 64), (1, 254), then (0, 0) three times.
  const int wu[8] = {255, 255, 0, 128, 1, 0, 0, 0}, wv[8] = {0, 255, 255, 64, 254, 0, 0, 0};
  f8 s, t;
  for (int k = 0; k < 8; ++k) {
    s[k] = 0.5f + static_cast<float>(wu[k]) / 256.0f;
    t[k] = 0.5f + static_cast<float>(wv[k]) / 256.0f;
  }
  const uint8_t want[5][4] = {
      {254, 1, 13, 1}, {14, 0, 1, 253}, {10, 14, 254, 1}, {99, 98, 41, 107}, {10, 15, 252, 3}};
  for (const raster::PrecisionModel& m : {raster::llvmpipeModel(), referenceFilteringBytes()}) {
    const TexelLanes r = raster::sampleLanes(tex, lin, m, s, t, 0xffu);
    ASSERT_FALSE(r.per_lane);
    for (int k = 0; k < 5; ++k) {
      const float got[4] = {r.r[k], r.g[k], r.b[k], r.a[k]};
      for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(std::bit_cast<uint32_t>(got[c]),
                  std::bit_cast<uint32_t>(raster::floatFromUnorm(want[k][c], 8, m.unorm_decode)))
            << "lane " << k << " channel " << c;
      }
      const glm::vec4 v = raster::sample(tex, lin, m, s[k], t[k]);
      EXPECT_EQ(got[0], v.r) << "lane " << k;
      EXPECT_EQ(got[3], v.a) << "lane " << k;
    }
  }
}

// From 2 sub-texel bits on, the vector form rounds u 2^bits in float and
// subtracts 2^(bits - 1) (sample_lanes.cpp): by hand at 2 bits, where the
// even integer subtracted is smallest, (u - 1/2) 4 = 0.5, 1.5, 2.5, 3.5 are
// ties to 0, 2, 2, 4; 1 and 3 are exact; -0.5 is a tie to 0.
TEST(SampleLanes, TheFloatCoordinateRoundsTiesToEvenAtTwoBits) {
  const raster::ColorSurface surface = rampSurface();
  const raster::Texture tex = raster::Texture::rectangle(surface);
  const SamplerState lin{Filter::Bilinear};
  raster::PrecisionModel m = raster::referenceModel();
  m.subtexel_bits = 2;
  const f8 s = {0.625f, 0.875f, 1.125f, 1.375f, 0.75f, 1.25f, 0.375f, 0.5f};
  const TexelLanes r = raster::sampleLanes(tex, lin, m, s, raster::simd::splat<f8>(0.5f), 0xffu);
  ASSERT_FALSE(r.per_lane);
  const float want[8] = {0.0f, 0.5f, 0.5f, 1.0f, 0.25f, 0.75f, 0.0f, 0.0f};
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(r.r[k], want[k]) << "lane " << k;
    EXPECT_EQ(r.r[k], raster::sample(tex, lin, m, s[k], 0.5f).r) << "lane " << k;
  }
}

// Every sub-texel precision (0 and 1 take the double form, 2..12 the float
// one) at the coordinate's ties, a float either side of each, negative
// coordinates and ones near the vector form's limit of 2^18 texels, where
// u 2^12 nears 2^30: every lane is sample()'s bits.
TEST(SampleLanes, TheCoordinateIsTheDoubleRuleAtEveryBitCount) {
  constexpr int kW = 64;
  raster::ColorSurface surface(kW, 2, ColorFormat::R32F);
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < kW; ++x) {
      const auto v = static_cast<float>(x + kW * y);
      std::memcpy(surface.row(y) + 4 * x, &v, 4);
    }
  }
  const raster::Texture tex = raster::Texture::rectangle(surface);
  const SamplerState lin{Filter::Bilinear, Wrap::Repeat, Wrap::ClampToEdge};
  std::vector<float> us;
  for (int bits = 0; bits <= 12; ++bits) {
    const double step = 1.0 / static_cast<double>(1 << bits);
    for (const double n : {0.0, 1.0, 2.0, 3.0, 7.0, 100.0, 4095.0, -1.0, -2.0, -3.0, -4096.0})
      us.push_back(static_cast<float>(0.5 + (n + 0.5) * step));
  }
  for (const float big : {262143.0f, 262143.5f, 131072.25f, -262143.0f, -131071.75f, 0.0f, -0.0f,
                          0x1p-30f, -0x1p-30f})
    us.push_back(big);
  std::vector<float> lanes;
  for (const float u : us) {
    lanes.push_back(u);
    lanes.push_back(std::nextafter(u, -INFINITY));
    lanes.push_back(std::nextafter(u, INFINITY));
  }
  while (lanes.size() % 8 != 0)
    lanes.push_back(0.5f);
  int vector_calls = 0, calls = 0;
  for (int bits = 0; bits <= 12; ++bits) {
    raster::PrecisionModel m = raster::referenceModel();
    m.subtexel_bits = static_cast<uint8_t>(bits);
    for (size_t i = 0; i < lanes.size(); i += 8) {
      f8 s;
      for (int k = 0; k < 8; ++k)
        s[k] = lanes[i + k];
      const f8 t = raster::simd::splat<f8>(1.0f) - s * (1.0f / 262144.0f);
      const TexelLanes r = raster::sampleLanes(tex, lin, m, s, t, 0xffu);
      ++calls;
      vector_calls += r.per_lane ? 0 : 1;
      expectLanesAreSample(tex, lin, m, s, t, 0xffu, r, "bits " + std::to_string(bits));
    }
  }
  EXPECT_EQ(vector_calls, calls);  // every lane below the limit: none went lane by lane
}

// The vector decode of a byte (no division) against the quotient, for every
// byte in every channel, under both decode rules.
TEST(SampleLanes, TheByteDecodeIsTheQuotientForEveryByte) {
  raster::ColorSurface surface(256, 1, ColorFormat::RGBA8_UNORM);
  for (int i = 0; i < 256; ++i) {
    for (int c = 0; c < 4; ++c)
      surface.row(0)[4 * i + c] = static_cast<uint8_t>(i + 64 * c);
  }
  const raster::Texture tex = raster::Texture::rectangle(surface);
  raster::PrecisionModel reciprocal = raster::referenceModel();
  reciprocal.unorm_decode = raster::UnormDecode::TimesReciprocal;
  for (const raster::PrecisionModel& m : {raster::referenceModel(), reciprocal}) {
    const bool divide = m.unorm_decode == raster::UnormDecode::Divide;
    for (int i0 = 0; i0 < 256; i0 += 8) {
      f8 s;
      for (int k = 0; k < 8; ++k)
        s[k] = static_cast<float>(i0 + k) + 0.5f;
      const TexelLanes r =
          raster::sampleLanes(tex, SamplerState{}, m, s, raster::simd::splat<f8>(0.5f), 0xffu);
      ASSERT_FALSE(r.per_lane);
      for (int k = 0; k < 8; ++k) {
        const float got[4] = {r.r[k], r.g[k], r.b[k], r.a[k]};
        for (int c = 0; c < 4; ++c) {
          const auto byte = static_cast<float>((i0 + k + 64 * c) & 255);
          const float want = divide ? byte / 255.0f : byte * (1.0f / 255.0f);
          ASSERT_EQ(std::bit_cast<uint32_t>(got[c]), std::bit_cast<uint32_t>(want))
              << "byte " << byte << (divide ? " divide" : " times reciprocal");
        }
      }
    }
  }
}

TEST(SampleLanes, WhatTheVectorFormDoesNotCoverGoesLaneByLane) {
  const raster::ColorSurface surface = randomSurface(ColorFormat::RGBA8_UNORM, 16, 16, 3);
  const raster::Texture tex = raster::Texture::tex2D(surface);
  const SamplerState lin{Filter::Bilinear};
  const raster::PrecisionModel m = raster::referenceModel();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  f8 s = raster::simd::splat<f8>(0.3f), t = raster::simd::splat<f8>(0.6f);
  // A NaN outside the mask addresses nothing and keeps the vector form.
  s[5] = nan;
  TexelLanes r = raster::sampleLanes(tex, lin, m, s, t, 0xdfu);
  EXPECT_FALSE(r.per_lane);
  expectLanesAreSample(tex, lin, m, s, t, 0xdfu, r, "dead NaN");
  // Live NaN, infinity, and a coordinate of 2^18 texels: lane by lane.
  for (const float bad : {nan, inf, -inf, 262144.0f / 16.0f, -262144.0f / 16.0f}) {
    f8 sb = s;
    sb[2] = bad;
    r = raster::sampleLanes(tex, lin, m, sb, t, 0xdfu);
    EXPECT_TRUE(r.per_lane) << bad;
    expectLanesAreSample(tex, lin, m, sb, t, 0xdfu, r, "live " + std::to_string(bad));
  }
  // Just inside the limit stays in vectors (repeat wraps it into the image).
  f8 far = s;
  far[2] = 262143.0f / 16.0f;
  const SamplerState repeat{Filter::Bilinear, Wrap::Repeat, Wrap::Repeat};
  r = raster::sampleLanes(tex, repeat, m, far, t, 0xdfu);
  EXPECT_FALSE(r.per_lane);
  expectLanesAreSample(tex, repeat, m, far, t, 0xdfu, r, "far");
  // A 1D texture and a depth texture.
  const raster::ColorSurface row = randomSurface(ColorFormat::R32F, 16, 1, 4);
  const raster::Texture one_d = raster::Texture::tex1D(row);
  r = raster::sampleLanes(one_d, lin, m, s, t, 0xdfu);
  EXPECT_TRUE(r.per_lane);
  expectLanesAreSample(one_d, lin, m, s, t, 0xdfu, r, "1D");
  raster::DepthStencilSurface depth(16, 16, raster::DepthFormat::D32_FLOAT_S8_UINT);
  depth.clear(0.25f, 0);
  const raster::Texture depth_tex = raster::Texture::depth2D(depth);
  r = raster::sampleLanes(depth_tex, lin, m, s, t, 0xdfu);
  EXPECT_TRUE(r.per_lane);
  expectLanesAreSample(depth_tex, lin, m, s, t, 0xdfu, r, "depth");
}

// Textures sampled at one coordinate in one call: each result is the
// texture's own sampleLanes, bit for bit, and a texture of the kind and size
// of the last one whose taps ran in vectors reuses them (shared_taps).
TEST(SampleLanes, TexturesSampledTogetherAreEachSampledAlone) {
  const raster::ColorSurface light = randomSurface(ColorFormat::RGBA8_UNORM, 13, 7, 11);
  const raster::ColorSurface albedo = randomSurface(ColorFormat::RGBA8_UNORM, 13, 7, 12);
  const raster::ColorSurface depth = randomSurface(ColorFormat::R32F, 13, 7, 13);
  const raster::ColorSurface narrow = randomSurface(ColorFormat::RGBA8_UNORM, 9, 7, 14);
  const raster::ColorSurface half = randomSurface(ColorFormat::RGBA16F, 13, 7, 15);
  const raster::Texture textures[] = {
      raster::Texture::tex2D(light),      raster::Texture::tex2D(albedo),
      raster::Texture::tex2D(depth),      raster::Texture::tex2D(narrow),
      raster::Texture::tex2D(half),       raster::Texture::rectangle(light),
      raster::Texture::rectangle(albedo),
  };
  const raster::Texture* const all[] = {&textures[0], &textures[1], &textures[2], &textures[3],
                                        &textures[4], &textures[5], &textures[6]};
  // Under the reference model every texture runs in vectors: the albedo and
  // the R32F texture reuse the light's taps, the 9-wide one computes its own,
  // the RGBA16F one after it too, the first rectangle its own, the second
  // rectangle the first's.
  const bool reference_shares[] = {false, true, true, false, false, false, true};
  // Bytes filtered (RGBA8) and values (R32F, RGBA16F) both in vectors: the
  // R32F texture, of the light's size, computes its own taps.
  const raster::PrecisionModel bytes = referenceFilteringBytes();
  const bool bytes_shares[] = {false, true, false, false, false, false, true};
  const raster::PrecisionModel models[] = {raster::referenceModel(), raster::llvmpipeModel(),
                                           bytes};
  std::mt19937 rng(24);
  std::uniform_real_distribution<float> coord(-0.75f, 1.75f);
  std::uniform_int_distribution<unsigned> masks(1, 255);
  int shared = 0;
  for (int model = 0; model < 3; ++model) {
    const raster::PrecisionModel& m = models[model];
    for (const Filter filter : {Filter::Nearest, Filter::Bilinear}) {
      for (const Wrap wrap : {Wrap::ClampToEdge, Wrap::Repeat}) {
        const SamplerState sm{filter, wrap, wrap};
        for (int round = 0; round < 20; ++round) {
          f8 s, t;
          for (int k = 0; k < 8; ++k)
            s[k] = coord(rng), t[k] = coord(rng);
          const unsigned mask = round % 2 == 0 ? 0xffu : masks(rng);
          TexelLanes together[7];
          raster::sampleLanes(all, sm, m, s, t, mask, together);
          const raster::Texture* last_vector = nullptr;
          bool last_filtered_bytes = false;
          for (int i = 0; i < 7; ++i) {
            const raster::Texture& tex = textures[i];
            const std::string where = "texture " + std::to_string(i);
            const TexelLanes alone = raster::sampleLanes(tex, sm, m, s, t, mask);
            ASSERT_FALSE(alone.shared_taps) << where;
            ASSERT_EQ(together[i].per_lane, alone.per_lane) << where;
            const f8 got[4] = {together[i].r, together[i].g, together[i].b, together[i].a};
            const f8 want[4] = {alone.r, alone.g, alone.b, alone.a};
            for (int c = 0; c < 4; ++c) {
              for (int k = 0; k < 8; ++k) {
                ASSERT_EQ(std::bit_cast<uint32_t>(got[c][k]), std::bit_cast<uint32_t>(want[c][k]))
                    << where << " channel " << c << " lane " << k;
              }
            }
            expectLanesAreSample(tex, sm, m, s, t, mask, together[i], where);
            const bool filters_bytes = filter == Filter::Bilinear &&
                                       m.unorm8_filter == raster::Unorm8Filter::FixedPoint8 &&
                                       tex.colorFace(0)->format() == ColorFormat::RGBA8_UNORM;
            const bool fits = last_vector != nullptr && last_vector->kind() == tex.kind() &&
                              last_vector->width() == tex.width() &&
                              last_vector->height() == tex.height() &&
                              last_filtered_bytes == filters_bytes;
            EXPECT_EQ(together[i].shared_taps, !alone.per_lane && fits) << where;
            if (model == 0 || (model == 2 && filter == Filter::Bilinear)) {
              EXPECT_EQ(together[i].shared_taps, (model == 0 ? reference_shares : bytes_shares)[i])
                  << where;
            }
            if (!alone.per_lane && !together[i].shared_taps) {
              last_vector = &tex;
              last_filtered_bytes = filters_bytes;
            }
            shared += together[i].shared_taps ? 1 : 0;
          }
        }
      }
    }
  }
  EXPECT_GT(shared, 0);
}

// A surface assigned to the object a texture views is what the next sample reads.
TEST(SampleLanes, ReadsTheViewedSurfaceAsItIsNow) {
  raster::ColorSurface surface = randomSurface(ColorFormat::RGBA8_UNORM, 8, 8, 5);
  const raster::Texture tex = raster::Texture::tex2D(surface);
  const SamplerState lin{Filter::Bilinear};
  const raster::PrecisionModel m = raster::referenceModel();
  const f8 s = raster::simd::splat<f8>(0.4f), t = raster::simd::splat<f8>(0.7f);
  const TexelLanes before = raster::sampleLanes(tex, lin, m, s, t, 0xffu);
  surface = randomSurface(ColorFormat::RGBA8_UNORM, 8, 8, 6);
  const TexelLanes after = raster::sampleLanes(tex, lin, m, s, t, 0xffu);
  ASSERT_FALSE(after.per_lane);
  const raster::Texture fresh = raster::Texture::tex2D(surface);
  EXPECT_NE(before.g[0], after.g[0]);
  for (int k = 0; k < 8; ++k)
    EXPECT_EQ(after.g[k], raster::sample(fresh, lin, m, s[k], t[k]).g) << k;
}

}  // namespace
