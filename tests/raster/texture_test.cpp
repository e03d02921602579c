// Textures: bilinear weights quantized to the model's sub-texel bits, wrap
// modes, rectangle and 1D addressing, texel fetch, GL cube-face selection at
// the face diagonals, render-to-texture and the read/write hazard
// (docs/precision.md, "Textures").
#include <gtest/gtest.h>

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
  m.subtexel_bits = 8;
  // At texel centres the weights are 0 and 1: the texel itself.
  EXPECT_EQ(raster::sample(tex, lin, m, 0.75f).r, 1.0f);
  EXPECT_EQ(raster::sample(tex, lin, m, 0.25f).r, 0.0f);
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
