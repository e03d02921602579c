// Textures: bilinear weights quantized to the model's sub-texel bits, wrap
// modes, rectangle and 1D addressing, texel fetch, GL cube-face selection at
// the face diagonals, render-to-texture and the read/write hazard
// (docs/precision.md, "Textures").
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "raster/convert.hpp"
#include "raster/texel.hpp"
#include "raster/texture.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using raster::Filter;
using raster::SamplerState;
using raster::Wrap;

raster::ColorSurface rowOf(const std::vector<float>& values) {
  raster::ColorSurface s(static_cast<int>(values.size()), 1, raster::ColorFormat::R32F);
  for (size_t i = 0; i < values.size(); ++i)
    std::memcpy(s.row(0) + 4 * i, &values[i], 4);
  return s;
}

TEST(Texture, BilinearWeightsAreQuantizedToSubtexelBits) {
  const raster::ColorSurface s = rowOf({0.0f, 1.0f});
  const raster::Texture tex = raster::Texture::tex1D(s);
  const SamplerState lin{Filter::Bilinear, Wrap::ClampToEdge, Wrap::ClampToEdge};
  raster::PrecisionModel m = raster::referenceModel();
  // s = fl(2/3): u = s * 2 = 1.3333334, u - 1/2 = 0.8333334: with 8 bits
  // nearbyint(213.33) = 213, weight 213/256; with 4 bits 13/16.
  const float s_coord = (1.0f + 1.0f / 3.0f) / 2.0f;
  EXPECT_EQ(raster::sample(tex, lin, m, s_coord).r, 213.0f / 256.0f);
  m.subtexel_bits = 4;
  EXPECT_EQ(raster::sample(tex, lin, m, s_coord).r, 13.0f / 16.0f);
  // A tie in the fixed-point coordinate goes to even: u - 1/2 = 0.5 + 1/32 with
  // 4 bits is 8.5 units -> 8 (weight 1/2); 0.5 + 3/32 is 9.5 -> 10.
  EXPECT_EQ(raster::sample(tex, lin, m, (1.0f + 1.0f / 32.0f) / 2.0f).r, 0.5f);
  EXPECT_EQ(raster::subtexelCoordinate(1.0 + 3.0 / 32.0, 4), 10);
  // Outside int64_t the coordinate is x86's integer indefinite, -2^63. At
  // u = 2^55 (double's spacing 8 there) u - 1/2 rounds back to 2^55, and
  // 2^55 2^8 = 2^63 is one past int64_t; the double below, 2^55 - 8, gives
  // 2^63 - 2^11, in range.
  const int64_t indefinite = std::numeric_limits<int64_t>::min();
  EXPECT_EQ(raster::subtexelCoordinate(std::numeric_limits<double>::quiet_NaN(), 8), indefinite);
  EXPECT_EQ(raster::subtexelCoordinate(std::numeric_limits<double>::infinity(), 8), indefinite);
  EXPECT_EQ(raster::subtexelCoordinate(-std::numeric_limits<double>::infinity(), 8), indefinite);
  EXPECT_EQ(raster::subtexelCoordinate(36028797018963968.0, 8), indefinite);
  EXPECT_EQ(raster::subtexelCoordinate(36028797018963968.0 - 8.0, 8),
            std::numeric_limits<int64_t>::max() - 2047);
  m.subtexel_bits = 8;
  // At texel centres the weights are 0 and 1: the texel itself.
  EXPECT_EQ(raster::sample(tex, lin, m, 0.75f).r, 1.0f);
  EXPECT_EQ(raster::sample(tex, lin, m, 0.25f).r, 0.0f);
}

// llvmpipe's UNORM decode, fl(i x fl(1/255)): fl(1/255) is 0x3b808081, and
// 198 decodes one ulp above the quotient 198/255; 126 of the 256 bytes differ
// from the division (the other 130 agree, 0 and 255 among them).
TEST(Texture, UnormDecodeTimesReciprocalIsTheQuotientOrOneUlpOff) {
  using raster::UnormDecode;
  EXPECT_EQ(std::bit_cast<uint32_t>(raster::floatFromUnorm(1, 8, UnormDecode::TimesReciprocal)),
            0x3b808081u);
  EXPECT_EQ(raster::floatFromUnorm(198, 8, UnormDecode::TimesReciprocal), 0x1.8d8d9p-1f);
  EXPECT_EQ(raster::floatFromUnorm(198, 8, UnormDecode::Divide), 0x1.8d8d8ep-1f);
  int differing = 0;
  for (uint32_t i = 0; i < 256; ++i) {
    const float a = raster::floatFromUnorm(i, 8, UnormDecode::Divide);
    const float b = raster::floatFromUnorm(i, 8, UnormDecode::TimesReciprocal);
    differing += a != b;
    EXPECT_LE(std::fabs(a - b), std::nextafter(a, 2.0f) - a) << i;
  }
  EXPECT_EQ(differing, 126);
  EXPECT_EQ(raster::floatFromUnorm(255, 8, UnormDecode::TimesReciprocal), 1.0f);
  // Sampling decodes by the model's rule; fetch without a model divides.
  raster::ColorSurface s(1, 1);
  s.clear({198, 0, 255, 1});
  const raster::Texture tex = raster::Texture::tex2D(s);
  const raster::PrecisionModel lp = raster::llvmpipeModel();
  EXPECT_EQ(raster::sample(tex, SamplerState{}, lp, 0.5f, 0.5f).r, 0x1.8d8d9p-1f);
  EXPECT_EQ(tex.fetch(0, 0).r, 0x1.8d8d8ep-1f);
}

// llvmpipe's 8-bit filter: weights of 8 bits, each lerp p + ((w (q - p) +
// 128) >> 8) with the shift flooring, x then y, the byte decoded after. On a
// 2 x 2 texture at s = 0.375 (u - 1/2 = 0.25: w = 64) and t = 0.5 (w = 128):
// top lerp8(64, 0, 255) = (16320 + 128) >> 8 = 64, bottom lerp8(64, 10, 13)
// = 10 + (320 >> 8) = 11, then lerp8(128, 64, 11) = 64 + (-6656 >> 8) = 38.
// A negative step floors: lerp8(200, 10, 0) = 10 + (-1872 >> 8) = 2 (the
// exact 2.1875 rounds to 2, the float filter's 2.1875 / 255 stays).
TEST(Texture, FixedPoint8FilterLerpsBytesAlongXThenY) {
  raster::ColorSurface s(2, 2);
  const uint8_t texels[2][2][4] = {{{0, 10, 0, 255}, {255, 0, 0, 255}},
                                   {{10, 10, 0, 255}, {13, 0, 0, 255}}};
  for (int j = 0; j < 2; ++j)
    std::memcpy(s.row(j), texels[j], 8);
  const raster::Texture tex = raster::Texture::tex2D(s);
  const SamplerState lin{Filter::Bilinear, Wrap::ClampToEdge, Wrap::ClampToEdge};
  raster::PrecisionModel m = raster::referenceModel();
  m.unorm8_filter = raster::Unorm8Filter::FixedPoint8;
  const glm::vec4 v = raster::sample(tex, lin, m, 0.375f, 0.5f);
  EXPECT_EQ(v.r, 38.0f / 255.0f);
  // Green: top lerp8(64, 10, 0) = 10 + (-512 >> 8) = 8, bottom lerp8(64, 10, 0) = 8.
  EXPECT_EQ(v.g, 8.0f / 255.0f);
  EXPECT_EQ(v.a, 1.0f);
  // w = 200 along x alone (t at the first row's centre): u - 1/2 = 200/256.
  const float s200 = (0.5f + 200.0f / 256.0f) / 2.0f;
  EXPECT_EQ(raster::sample(tex, lin, m, s200, 0.25f).g, 2.0f / 255.0f);
  m.unorm8_filter = raster::Unorm8Filter::Float;
  EXPECT_EQ(raster::sample(tex, lin, m, s200, 0.25f).g, 10.0f / 255.0f * (56.0f / 256.0f));
}

// llvmpipe's float filter: the weight frac(max(min(fl(s W), W) - 1/2, 0))
// unquantized, each lerp one fused multiply-add. On a 2-texel RGBA32F row
// at s = 0.375 + 2^-21 the weight is 0.25 + 2^-20, which 8 sub-texel bits
// make 0.25; with p = 0x1.f8p+0 and q = 0x1.0c2p+1 the fused lerp is
// 0x1.000802p+1, p + fl(a (q - p)) would be 0x1.0008p+1. Left of the first
// texel centre the weight is 0: the texel itself, where the weighted sum of
// two equal clamped taps is not always exact.
TEST(Texture, FusedLerpWeightsAreUnquantizedAndEachLerpIsOneRounding) {
  raster::ColorSurface s(2, 1, raster::ColorFormat::RGBA32F);
  const float row[8] = {0x1.f8p+0f, 0.1f, 0, 1, 0x1.0c2p+1f, 0.7f, 0, 1};
  std::memcpy(s.row(0), row, sizeof row);
  const raster::Texture tex = raster::Texture::tex2D(s);
  const SamplerState lin{Filter::Bilinear, Wrap::ClampToEdge, Wrap::ClampToEdge};
  raster::PrecisionModel m = raster::referenceModel();
  m.float_filter = raster::FloatFilter::FusedLerp;
  const float at = 0.375f + 0x1p-21f;
  EXPECT_EQ(raster::sample(tex, lin, m, at, 0.5f).r, 0x1.000802p+1f);
  EXPECT_NE(raster::sample(tex, lin, m, at, 0.5f).r, 0x1.0008p+1f);
  EXPECT_EQ(raster::sample(tex, lin, m, -0.1f, 0.5f).g, 0.1f);
  m.float_filter = raster::FloatFilter::WeightedSum;  // the weight 0.25
  EXPECT_EQ(raster::sample(tex, lin, m, at, 0.5f).r, 0x1.f8p+0f * 0.75f + 0x1.0c2p+1f * 0.25f);
}

TEST(Texture, NearestWrapRectangleAndFetch) {
  const raster::ColorSurface s = rowOf({10.0f, 11.0f, 12.0f, 13.0f});
  const raster::PrecisionModel m = raster::referenceModel();
  const raster::Texture tex = raster::Texture::tex1D(s);
  const SamplerState clamp{}, repeat{Filter::Nearest, Wrap::Repeat, Wrap::Repeat};
  EXPECT_EQ(raster::sample(tex, clamp, m, 0.3f).r, 11.0f);    // floor(1.2)
  EXPECT_EQ(raster::sample(tex, clamp, m, 1.1f).r, 13.0f);    // floor(4.4) clamped to 3
  EXPECT_EQ(raster::sample(tex, repeat, m, 1.1f).r, 10.0f);   // 4 mod 4
  EXPECT_EQ(raster::sample(tex, repeat, m, -0.1f).r, 13.0f);  // floor(-0.4) = -1 -> 3
  const SamplerState lin_repeat{Filter::Bilinear, Wrap::Repeat, Wrap::Repeat};
  EXPECT_EQ(raster::sample(tex, lin_repeat, m, 1.0f).r,
            11.5f);  // between texel 3 and texel 0 (wrapped)
  raster::ColorSurface r2(4, 2, raster::ColorFormat::R32F);
  r2.clearColor(glm::vec4(5.0f));
  const raster::Texture rect = raster::Texture::rectangle(r2);
  EXPECT_EQ(raster::sample(rect, clamp, m, 2.5f, 1.5f).r, 5.0f);
  EXPECT_EQ(rect.fetch(3, 1), glm::vec4(5.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(rect.fetch(4, 0), glm::vec4(0.0f));  // outside: zero
  EXPECT_THROW(raster::Texture::tex1D(r2), raster::InvalidArgument);
}

TEST(Texture, CubeFaceSelectionAtTheFaceDiagonals) {
  using raster::cubeFace;
  EXPECT_EQ(cubeFace({1, 1, 0}).face, 0);  // |x| = |y|: x wins
  EXPECT_EQ(cubeFace({-1, 1, 0}).face, 1);
  EXPECT_EQ(cubeFace({0, 1, 1}).face, 2);  // |y| = |z|: y wins
  EXPECT_EQ(cubeFace({0, -1, -1}).face, 3);
  EXPECT_EQ(cubeFace({1, 1, 1}).face, 0);  // the corner: x
  EXPECT_EQ(cubeFace({0.5f, 0.5f, -1}).face, 5);
  // +X: sc = -rz, tc = -ry: (1, 0.5, -0.25) -> s = (0.25 + 1) / 2, t = (-0.5 + 1) / 2.
  const raster::CubeCoord c = cubeFace({1.0f, 0.5f, -0.25f});
  EXPECT_EQ(c.s, 0.625f);
  EXPECT_EQ(c.t, 0.25f);
  // +Y: sc = rx, tc = rz; -Z: sc = -rx, tc = -ry.
  EXPECT_EQ(cubeFace({0.5f, 1.0f, 0.5f}).s, 0.75f);
  EXPECT_EQ(cubeFace({0.5f, 1.0f, 0.5f}).t, 0.75f);
  EXPECT_EQ(cubeFace({0.5f, 0.0f, -1.0f}).s, 0.25f);
  // Sampling picks the face's texels.
  std::vector<raster::ColorSurface> faces;
  for (int f = 0; f < 6; ++f) {
    faces.emplace_back(2, 2, raster::ColorFormat::R32F);
    faces.back().clearColor(glm::vec4(static_cast<float>(f)));
  }
  const raster::Texture cube =
      raster::Texture::cube({&faces[0], &faces[1], &faces[2], &faces[3], &faces[4], &faces[5]});
  for (int f = 0; f < 6; ++f) {
    glm::vec3 dir(0.0f);
    dir[f / 2] = (f % 2 == 0) ? 1.0f : -1.0f;
    EXPECT_EQ(
        raster::sampleCube(cube, SamplerState{Filter::Bilinear}, raster::referenceModel(), dir).r,
        static_cast<float>(f));
  }
}

// Doubles what it fetches from the bound texture at its own pixel.
struct DoubleFetch {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* source = nullptr;
  auto sampledTextures() const { return std::array{source}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    out.color[0] = 2.0f * source->fetch(in.x, in.y);
  }
};

struct DepthReader {
  static constexpr raster::FragmentTraits traits{};
  const raster::Texture* source = nullptr;
  auto sampledTextures() const { return std::array{source}; }
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<0>&) const {}
};

TEST(Texture, RenderToTextureAndTheReadWriteHazard) {
  const std::vector<glm::vec4> quad = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1},
                                       {-1, -1, 0, 1}, {1, 1, 0, 1},  {-1, 1, 0, 1}};
  raster::ColorSurface a(16, 16, raster::ColorFormat::R32F), b(16, 16, raster::ColorFormat::R32F);
  raster::DepthStencilSurface ds(16, 16, raster::DepthFormat::D32_FLOAT_S8_UINT);
  ds.clear(1.0f, 0);
  raster::Device d({.threads = 2});
  raster::Framebuffer to_a;
  to_a.color[0] = &a;
  to_a.depth_stencil = &ds;
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = true;
  d.draw(to_a, s, std::span<const glm::vec4>(quad), shaders::ClipPositionVertex{},
         shaders::ConstantColor{glm::vec4(1.5f)});
  const raster::Texture tex_a = raster::Texture::tex2D(a);
  raster::Framebuffer to_b;
  to_b.color[0] = &b;
  d.draw(to_b, raster::PipelineState{}, std::span<const glm::vec4>(quad),
         shaders::ClipPositionVertex{}, DoubleFetch{&tex_a});
  EXPECT_EQ(b.texel(7, 9).r, 3.0f);
  // The depth the first pass wrote, sampled as a texture: window z of NDC 0.
  const raster::Texture depth = raster::Texture::depth2D(ds);
  EXPECT_EQ(raster::sample(depth, SamplerState{}, raster::referenceModel(), 0.5f, 0.5f).r, 0.5f);
  // Sampling a surface the draw renders into is refused.
  EXPECT_THROW(d.draw(to_a, raster::PipelineState{}, std::span<const glm::vec4>(quad),
                      shaders::ClipPositionVertex{}, DoubleFetch{&tex_a}),
               raster::InvalidArgument);
  raster::Framebuffer into_depth;
  into_depth.color[0] = &b;
  into_depth.depth_stencil = &ds;
  EXPECT_THROW(d.draw(into_depth, raster::PipelineState{}, std::span<const glm::vec4>(quad),
                      shaders::ClipPositionVertex{}, DepthReader{&depth}),
               raster::InvalidArgument);
}

}  // namespace

namespace {

// The inline R32F fetch reads the stored bits as the general decode does
// (NaN payloads, -0, denormals kept), gives (v, 0, 0, 1), and outside the
// image or on another face falls back to the general rule's (0, 0, 0, 0).
TEST(Texture, R32fFetchIsTheStoredBitsAndOutsideIsZero) {
  const float nan = std::bit_cast<float>(0x7fc12345u), denormal = std::bit_cast<float>(0x00000001u);
  raster::ColorSurface s(3, 2, raster::ColorFormat::R32F);
  const float values[6] = {-0.0f, nan, denormal, 1e30f, -2.5f, 0.25f};
  for (int k = 0; k < 6; ++k)
    std::memcpy(s.row(k / 3) + 4 * (k % 3), &values[k], 4);
  for (const raster::Texture& tex : {raster::Texture::tex2D(s), raster::Texture::rectangle(s)}) {
    for (int k = 0; k < 6; ++k) {
      const glm::vec4 t = tex.fetch(k % 3, k / 3);
      EXPECT_EQ(std::bit_cast<uint32_t>(t.r), std::bit_cast<uint32_t>(values[k])) << k;
      EXPECT_EQ(std::bit_cast<uint32_t>(t.r), std::bit_cast<uint32_t>(s.texel(k % 3, k / 3).r));
      EXPECT_EQ(t.g, 0.0f);
      EXPECT_EQ(t.b, 0.0f);
      EXPECT_EQ(t.a, 1.0f);
    }
    for (const auto [i, j, face] : {std::array{-1, 0, 0}, std::array{3, 0, 0}, std::array{0, 2, 0},
                                    std::array{0, -1, 0}, std::array{0, 0, 1}}) {
      EXPECT_EQ(tex.fetch(i, j, face), glm::vec4(0.0f)) << i << "," << j << " face " << face;
    }
  }
}

}  // namespace

namespace {

uint32_t bits(float v) {
  return std::bit_cast<uint32_t>(v);
}

void expectFetchIsTheGeneralDecode(const raster::Texture& tex, const raster::ColorSurface& s,
                                   int face) {
  for (int j = 0; j < s.height(); ++j) {
    for (int i = 0; i < s.width(); ++i) {
      const glm::vec4 fast = tex.fetch(i, j, face);
      const glm::vec4 general = raster::decodeTexel(
          s.format(), s.row(j) + static_cast<size_t>(i) * raster::bytesPerPixel(s.format()));
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(bits(fast[c]), bits(general[c]))
            << i << "," << j << " face " << face << " c" << c;
    }
  }
}

// Every fast format's inline fetch gives decodeTexel's bits for every stored
// value (all 256 bytes in each RGBA8 channel, all 65536 R16 values, float
// NaN payloads, -0 and denormals), the hand-computed quotients at the UNORM
// edges, every half (denormals, -0, infinities, NaN payloads), and each
// cube face its own texels.
TEST(Texture, InlineFetchOfEveryFastFormatIsTheGeneralDecode) {
  raster::ColorSurface rgba8(256, 1, raster::ColorFormat::RGBA8_UNORM);
  for (int i = 0; i < 256; ++i) {
    for (int c = 0; c < 4; ++c)
      rgba8.row(0)[4 * i + c] = static_cast<uint8_t>(i + 64 * c);
  }
  const raster::Texture t8 = raster::Texture::tex2D(rgba8);
  expectFetchIsTheGeneralDecode(t8, rgba8, 0);
  EXPECT_EQ(bits(t8.fetch(1, 0).r), 0x3b808081u);    // 1 / 255
  EXPECT_EQ(bits(t8.fetch(128, 0).r), 0x3f008081u);  // 128 / 255
  EXPECT_EQ(bits(t8.fetch(254, 0).r), 0x3f7efeffu);  // 254 / 255
  EXPECT_EQ(t8.fetch(255, 0).r, 1.0f);
  EXPECT_EQ(t8.fetch(0, 0).r, 0.0f);

  raster::ColorSurface r16(256, 256, raster::ColorFormat::R16_UNORM);
  for (int v = 0; v < 65536; ++v) {
    const auto u = static_cast<uint16_t>(v);
    std::memcpy(r16.row(v / 256) + 2 * (v % 256), &u, 2);
  }
  const raster::Texture t16 = raster::Texture::tex2D(r16);
  expectFetchIsTheGeneralDecode(t16, r16, 0);
  EXPECT_EQ(bits(t16.fetch(1, 0).r), 0x37800080u);      // 1 / 65535
  EXPECT_EQ(bits(t16.fetch(0, 128).r), 0x3f000080u);    // 32768 / 65535
  EXPECT_EQ(bits(t16.fetch(254, 255).r), 0x3f7fff00u);  // 65534 / 65535
  EXPECT_EQ(t16.fetch(255, 255), glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));

  raster::ColorSurface s16(256, 256, raster::ColorFormat::R16_SINT);  // every value
  for (int v = 0; v < 65536; ++v) {
    const auto i = static_cast<int16_t>(v - 32768);
    std::memcpy(s16.row(v / 256) + 2 * (v % 256), &i, 2);
  }
  expectFetchIsTheGeneralDecode(raster::Texture::tex2D(s16), s16, 0);

  raster::ColorSurface rgba32(2, 2, raster::ColorFormat::RGBA32F);
  const float specials[16] = {-0.0f,
                              std::bit_cast<float>(0x7fc12345u),
                              std::bit_cast<float>(0x00000001u),
                              -1e38f,
                              1.0f,
                              2.0f,
                              3.0f,
                              std::bit_cast<float>(0xffc00001u),
                              0.5f,
                              -0.25f,
                              1e-40f,
                              7.0f,
                              std::numeric_limits<float>::infinity(),
                              0.0f,
                              -3.0f,
                              1e30f};
  std::memcpy(rgba32.row(0), specials, sizeof specials);
  const raster::Texture t32 = raster::Texture::tex2D(rgba32);
  expectFetchIsTheGeneralDecode(t32, rgba32, 0);
  EXPECT_EQ(bits(t32.fetch(0, 0).g), 0x7fc12345u);
  EXPECT_EQ(bits(t32.fetch(1, 0).a), 0xffc00001u);

  raster::ColorSurface rgba16f(128, 128, raster::ColorFormat::RGBA16F);  // every half, once
  for (int v = 0; v < 65536; ++v) {
    const auto h = static_cast<uint16_t>(v);
    std::memcpy(rgba16f.row(v / 512) + 2 * (v % 512), &h, 2);
  }
  const raster::Texture t16f = raster::Texture::tex2D(rgba16f);
  expectFetchIsTheGeneralDecode(t16f, rgba16f, 0);
  EXPECT_EQ(bits(t16f.fetch(0, 0).g), 0x33800000u);     // half 0x0001: 2^-24
  EXPECT_EQ(bits(t16f.fetch(0, 0).r), 0x00000000u);     // half 0x0000
  EXPECT_EQ(bits(t16f.fetch(0, 64).r), 0x80000000u);    // half 0x8000: -0
  EXPECT_EQ(bits(t16f.fetch(127, 61).a), 0x477fe000u);  // half 0x7bff: 65504
  EXPECT_EQ(bits(t16f.fetch(0, 62).r), 0x7f800000u);    // half 0x7c00: +inf
  EXPECT_EQ(bits(t16f.fetch(0, 62).g), 0x7f802000u);    // half 0x7c01: a signalling NaN, kept

  // The cube: face f's texels hold f, so a fetch that read face 0 for
  // every face would fail.
  std::vector<raster::ColorSurface> faces;
  for (int f = 0; f < 6; ++f) {
    faces.emplace_back(2, 2, raster::ColorFormat::R16_UNORM);
    const uint16_t v[4] = {static_cast<uint16_t>(f), static_cast<uint16_t>(100 + f),
                           static_cast<uint16_t>(200 + f), 65535};
    std::memcpy(faces.back().row(0), v, sizeof v);
  }
  const raster::Texture cube =
      raster::Texture::cube({&faces[0], &faces[1], &faces[2], &faces[3], &faces[4], &faces[5]});
  for (int f = 0; f < 6; ++f)
    expectFetchIsTheGeneralDecode(cube, faces[f], f);
  EXPECT_EQ(bits(cube.fetch(0, 0, 5).r), bits(5.0f / 65535.0f));
  for (const auto [i, j, face] : {std::array{-1, 0, 0}, std::array{2, 0, 3}, std::array{0, 2, 5},
                                  std::array{0, 0, 6}, std::array{0, 0, -1}}) {
    EXPECT_EQ(cube.fetch(i, j, face), glm::vec4(0.0f)) << i << "," << j << " face " << face;
  }
  EXPECT_EQ(t8.fetch(0, 0, 1), glm::vec4(0.0f));  // a 2D texture has no face 1
  EXPECT_EQ(t8.fetch(256, 0), glm::vec4(0.0f));
}

}  // namespace

namespace {

// A texture reads the surface object it views as it is at the fetch: a pass
// that assigns a new surface of the same size and format to that object is
// read, not the bytes the texture saw when it was made.
TEST(Texture, FetchReadsTheViewedSurfaceAsItIsNow) {
  for (const raster::ColorFormat f : {raster::ColorFormat::RGBA8_UNORM,
                                      raster::ColorFormat::RGBA16F, raster::ColorFormat::R32F}) {
    raster::ColorSurface s(4, 4, f);
    s.clearColor(glm::vec4(0.25f));
    const raster::Texture tex = raster::Texture::tex2D(s);
    EXPECT_EQ(tex.fetch(3, 3).r, s.texel(3, 3).r);
    raster::ColorSurface replacement(4, 4, f);
    replacement.clearColor(glm::vec4(1.0f));
    s = std::move(replacement);
    EXPECT_EQ(tex.fetch(3, 3).r, 1.0f) << static_cast<int>(f);
  }
}

}  // namespace

// Texture::fetchRedRow8: eight texels' red channels as fetch decodes each,
// for R32F, R16_SINT and depth; false where the eight leave the image or the
// format is another. D24 decodes by one double division rounded to float:
// 8388608 / (2^24 - 1) = 0.5 + 2.98023241e-8 lies above the midpoint
// 0.5 + 2^-25, so it rounds up to 0.5 + 2^-24 (0x3f000001).
TEST(Texture, RedRowsAreEachTexelsFetch) {
  const int w = 11, h = 3;
  raster::ColorSurface r32(w, h, raster::ColorFormat::R32F);
  raster::ColorSurface r16(w, h, raster::ColorFormat::R16_SINT);
  raster::DepthStencilSurface d24(w, h, raster::DepthFormat::D24_UNORM_S8_UINT);
  raster::DepthStencilSurface d32(w, h, raster::DepthFormat::D32_FLOAT_S8_UINT);
  const int16_t ints[] = {-32768, 32767, -1, 0, 1, 255, -256, 12345};
  const float floats[] = {-0.0f, std::numeric_limits<float>::quiet_NaN(), 1e-40f, -3.5f};
  const uint32_t keys24[] = {0, 1, 16777215, 8388608, 4194304, 12582911, 2, 16777214};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int16_t i = ints[(x + y) % 8];
      std::memcpy(r16.row(y) + 2 * x, &i, 2);
      const float f = floats[(x + 2 * y) % 4];
      std::memcpy(r32.row(y) + 4 * x, &f, 4);
      d24.depthRow(y)[x] = keys24[(x + 3 * y) % 8];
      d32.depthRow(y)[x] = std::bit_cast<uint32_t>(static_cast<float>(x + y) / 7.0f);
    }
  }
  const raster::Texture textures[] = {raster::Texture::tex2D(r32), raster::Texture::tex2D(r16),
                                      raster::Texture::depth2D(d24), raster::Texture::depth2D(d32)};
  for (const raster::Texture& t : textures) {
    for (int j = -1; j <= h; ++j) {
      for (int i = -1; i <= w - 7; ++i) {
        raster::simd::f8 red{};
        const bool inside = i >= 0 && i <= w - 8 && j >= 0 && j < h;
        ASSERT_EQ(t.fetchRedRow8(i, j, red), inside) << i << ", " << j;
        for (int k = 0; inside && k < 8; ++k) {
          const float want = t.fetch(i + k, j).r;
          EXPECT_EQ(std::bit_cast<uint32_t>(red[k]), std::bit_cast<uint32_t>(want))
              << "texel " << i + k << ", " << j;
        }
      }
    }
  }
  raster::simd::f8 red{};
  ASSERT_TRUE(textures[1].fetchRedRow8(0, 0, red));
  EXPECT_EQ(red[0], -32768.0f);
  EXPECT_EQ(red[1], 32767.0f);
  EXPECT_EQ(red[2], -1.0f);
  ASSERT_TRUE(textures[2].fetchRedRow8(0, 0, red));
  EXPECT_EQ(red[0], 0.0f);
  EXPECT_EQ(red[1], static_cast<float>(1.0 / 16777215.0));
  EXPECT_EQ(red[2], 1.0f);
  EXPECT_EQ(std::bit_cast<uint32_t>(red[3]), 0x3f000001u);
  // Stencil and formats without a row load.
  raster::ColorSurface rgba8(w, h);
  EXPECT_FALSE(raster::Texture::stencil2D(d24).fetchRedRow8(0, 0, red));
  EXPECT_FALSE(raster::Texture::tex2D(rgba8).fetchRedRow8(0, 0, red));
}

// R16_SINT is fetched inline (a fast format): the integer as a float.
TEST(Texture, SignedIntegerTexelsFetchAsTheirValue) {
  raster::ColorSurface s(2, 1, raster::ColorFormat::R16_SINT);
  const int16_t v[2] = {-32768, 300};
  std::memcpy(s.row(0), v, 4);
  const raster::Texture t = raster::Texture::tex2D(s);
  EXPECT_EQ(t.fetch(0, 0), glm::vec4(-32768.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(t.fetch(1, 0), glm::vec4(300.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(t.fetch(2, 0), glm::vec4(0.0f));
}

// Texture::fetchRow8: eight texels' four channels as fetch decodes each, for
// RGBA8 (every byte value) and R32F; false off the image and for other
// formats.
TEST(Texture, RowsAreEachTexelsFetch) {
  const int w = 70, h = 2;
  raster::ColorSurface rgba8(w, h);
  raster::ColorSurface r32(w, h, raster::ColorFormat::R32F);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < 4 * w; ++x)
      rgba8.row(y)[x] = static_cast<uint8_t>(x * 7 + y * 3);  // all 256 values
    for (int x = 0; x < w; ++x) {
      const float f = x % 5 == 0 ? std::numeric_limits<float>::quiet_NaN() : -0.75f * x;
      std::memcpy(r32.row(y) + 4 * x, &f, 4);
    }
  }
  for (const raster::Texture& t : {raster::Texture::tex2D(rgba8), raster::Texture::tex2D(r32)}) {
    for (int j = -1; j <= h; ++j) {
      for (int i = -1; i <= w - 7; ++i) {
        std::array<raster::simd::f8, 4> row{};
        const bool inside = i >= 0 && i <= w - 8 && j >= 0 && j < h;
        ASSERT_EQ(t.fetchRow8(i, j, row), inside) << i << ", " << j;
        for (int k = 0; inside && k < 8; ++k) {
          const glm::vec4 want = t.fetch(i + k, j);
          for (int c = 0; c < 4; ++c)
            EXPECT_EQ(bits(row[c][k]), bits(want[c])) << i + k << ", " << j << " c" << c;
        }
      }
    }
  }
  std::array<raster::simd::f8, 4> row{};
  ASSERT_TRUE(raster::Texture::tex2D(rgba8).fetchRow8(0, 0, row));
  EXPECT_EQ(bits(row[1][0]), 0x3ce0e0e1u);  // byte 7: 7 / 255
  EXPECT_EQ(row[3][0], 21.0f / 255.0f);
  raster::ColorSurface rgba32(w, h, raster::ColorFormat::RGBA32F);
  EXPECT_FALSE(raster::Texture::tex2D(rgba32).fetchRow8(0, 0, row));
  raster::DepthStencilSurface d(w, h, raster::DepthFormat::D24_UNORM_S8_UINT);
  EXPECT_FALSE(raster::Texture::depth2D(d).fetchRow8(0, 0, row));
}
