// The row form of fragment programs (raster/fragment_lanes.hpp): where the
// rasterizer takes it, and that it gives the one-sample form's bits, through
// whole draws (tests, counters, depth and stencil included) and lane by lane
// on special inputs against the glm program BlinnPhong was before it had a
// row form.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>

#include "shaders_cpp/copy.hpp"
#include "shaders_cpp/lighting.hpp"
#include "shaders_cpp/ssv03/soft_shadow_volume.hpp"
#include "shaders_cpp/wedge02/penumbra_wedge.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using raster::simd::f8;

// Writes its two varyings and z; counts the calls of each form.
struct FormCounter {
  static constexpr raster::FragmentTraits traits{.varyings = 2, .color_targets = 1};
  std::atomic<int>* rows;
  std::atomic<int>* samples;
  void operator()(const raster::FragmentInput<2>& in, raster::FragmentOutput<1>& out) const {
    ++*samples;
    out.color[0] = glm::vec4(in.varyings[0], in.varyings[1], in.z, 1.0f);
  }
  void operator()(const raster::FragmentLanes<2>& in, raster::FragmentLanesOutput<1>& out) const {
    ++*rows;
    out.color[0] = {in.varyings[0], in.varyings[1], in.z, raster::simd::splat<f8>(1.0f)};
  }
};
static_assert(raster::LaneFragmentProgram<FormCounter>);

// A program with only its one-sample form: FS's.
template <class FS>
struct SampleFormOnly {
  static constexpr raster::FragmentTraits traits = FS::traits;
  FS fs;
  auto sampledTextures() const requires requires(const FS& f) { f.sampledTextures(); }
  { return fs.sampledTextures(); }
  void operator()(const raster::FragmentInput<traits.varyings>& in,
                  raster::FragmentOutput<traits.color_targets>& out) const {
    fs(in, out);
  }
};
static_assert(!raster::LaneFragmentProgram<SampleFormOnly<shaders::BlinnPhong>>);
static_assert(raster::LaneFragmentProgram<shaders::BlinnPhong>);
static_assert(raster::LaneFragmentProgram<shaders::WorldPosition>);
static_assert(raster::LaneFragmentProgram<shaders::LightIntensityResolve>);
static_assert(raster::LaneFragmentProgram<shaders::CopyTexel>);
static_assert(raster::LaneFragmentProgram<shaders::SsvResolve>);

struct Vert {
  glm::vec4 clip;
  std::array<float, 8> v;
};
struct VertProgram {
  raster::VertexOutput<8> operator()(const Vert& v) const { return {v.clip, v.v}; }
};

// Random triangles over a w x h target with w in [0.5, 8.5], both windings,
// varyings that make unit-ish normals, positions and texture coordinates.
std::vector<Vert> randomScene(uint64_t seed, int w, int h, int count) {
  testing_support::Pcg32 rng(seed);
  auto real = [&](float lo, float hi) {
    return lo + (hi - lo) * static_cast<float>(rng.range(0, 1 << 20)) / static_cast<float>(1 << 20);
  };
  std::vector<Vert> out;
  out.reserve(3 * static_cast<size_t>(count));
  for (int i = 0; i < 3 * count; ++i) {
    const float wc = real(0.5f, 8.5f);
    const glm::vec2 win(rng.fixedCoord(-8.0f, static_cast<float>(w) + 8.0f),
                        rng.fixedCoord(-8.0f, static_cast<float>(h) + 8.0f));
    Vert v{testing_support::windowToClip(win, real(-0.9f, 0.9f), wc, w, h), {}};
    v.v = {real(-2, 2), real(-2, 2), real(-2, 2), real(-1, 1),
           real(-1, 1), real(-1, 1), real(-3, 3), real(-3, 3)};
    out.push_back(v);
  }
  return out;
}

// Bit-equal, or both NaN (GL leaves a NaN's payload open: precision.md §11).
bool sameFloat(float a, float b) {
  return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b) ||
         (std::isnan(a) && std::isnan(b));
}

// The textures a BlinnPhong reads: an RGBA8 albedo, an R32F visibility with
// special values (0, -0, NaN, infinity, a denormal, negatives), and an RGBA32F
// direct-light texture, all the target's size.
struct ShadingTextures {
  raster::ColorSurface albedo, visibility, direct;
  ShadingTextures(int w, int h, uint64_t seed)
      : albedo(16, 16),
        visibility(w, h, raster::ColorFormat::R32F),
        direct(w, h, raster::ColorFormat::RGBA32F) {
    testing_support::Pcg32 rng(seed);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 64; ++x)
        albedo.row(y)[x] = static_cast<uint8_t>(rng.range(0, 255));
    const float special[] = {0.0f,
                             -0.0f,
                             std::numeric_limits<float>::quiet_NaN(),
                             std::numeric_limits<float>::infinity(),
                             1e-40f,
                             -0.5f,
                             1.0f,
                             0.25f};
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float v = rng.range(0, 3) == 0 ? special[rng.range(0, 7)]
                                             : static_cast<float>(rng.range(0, 1024)) / 1024.0f;
        std::memcpy(visibility.row(y) + 4 * x, &v, 4);
        const float d[4] = {static_cast<float>(rng.range(0, 255)) / 255.0f,
                            static_cast<float>(rng.range(0, 255)) / 64.0f, 0.0f, 1.0f};
        std::memcpy(direct.row(y) + 16 * x, d, 16);
      }
    }
  }
};

shaders::BlinnPhong twoLightProgram(const raster::Texture* albedo, const raster::Texture* v,
                                    const raster::Texture* direct) {
  shaders::BlinnPhong fs;
  fs.eye = {0.3f, 1.5f, 3.5f};
  fs.ambient = glm::vec3(0.1f, 0.15f, -0.0f);
  fs.diffuse = {0.9f, 0.85f, 0.8f};
  fs.specular = glm::vec3(0.4f);
  fs.shininess = 37;
  fs.light_count = 3;
  fs.lights[0] = {{1.0f, 4.0f, 1.0f}, {2.0f, 1.9f, 1.8f}};
  fs.lights[1] = {{-3.0f, 2.0f, 0.5f}, {0.5f, 0.6f, 0.7f}};
  fs.lights[2] = {{0.0f, -4.0f, 2.0f}, {0.3f, 0.2f, 0.1f}};
  fs.visibility[0] = v;
  fs.direct[1] = direct;  // light 2: fully visible
  fs.albedo = albedo;
  return fs;
}

// Everything a draw leaves behind, for comparing two draws.
struct DrawResult {
  std::vector<float> color;
  std::vector<uint32_t> depth;
  std::vector<uint8_t> stencil;
  raster::DrawCounters counters;
};

// Two draws of the scene into a fresh RGBA32F target: depth LESS with
// writes, stencil ops on both faces, no culling; then the same geometry
// again under a depth-bounds test and a scissor, with depth EQUAL.
template <class FS>
DrawResult drawTwice(const std::vector<Vert>& scene, const FS& fs, int w, int h, bool counters) {
  raster::ColorSurface color(w, h, raster::ColorFormat::RGBA32F);
  color.clearColor({0.0f, 0.0f, 0.0f, 0.0f});
  raster::DepthStencilSurface ds(w, h, raster::DepthFormat::D24_UNORM_S8_UINT);
  ds.clear(0.75f, 0);
  raster::Framebuffer fb;
  fb.color[0] = &color;
  fb.depth_stencil = &ds;
  raster::PipelineState s;
  s.rasterizer.cull = raster::CullMode::None;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = true;
  s.depth_stencil.depth_func = raster::CompareFunc::Less;
  s.depth_stencil.stencil_test = true;
  s.depth_stencil.front.pass = raster::StencilOp::IncrWrap;
  s.depth_stencil.front.depth_fail = raster::StencilOp::Invert;
  s.depth_stencil.back.pass = raster::StencilOp::DecrWrap;
  s.depth_stencil.back.func = raster::CompareFunc::NotEqual;
  s.depth_stencil.back.ref = 3;
  raster::Device device({.threads = 2, .counters = counters});
  DrawResult r;
  r.counters = device.draw(fb, s, std::span<const Vert>(scene), VertProgram{}, fs);
  s.depth_stencil.depth_func = raster::CompareFunc::Equal;
  s.depth_stencil.depth_bounds_test = true;
  s.depth_stencil.depth_bounds_min = 0.2f;
  s.depth_stencil.depth_bounds_max = 0.6f;
  s.rasterizer.scissor_enable = true;
  s.rasterizer.scissor = {5, 9, w - 17, h - 20};
  r.counters += device.draw(fb, s, std::span<const Vert>(scene), VertProgram{}, fs);
  for (int y = 0; y < h; ++y) {
    const float* row = reinterpret_cast<const float*>(color.row(y));
    r.color.insert(r.color.end(), row, row + 4 * w);
    r.depth.insert(r.depth.end(), ds.depthRow(y), ds.depthRow(y) + w);
    r.stencil.insert(r.stencil.end(), ds.stencilRow(y), ds.stencilRow(y) + w);
  }
  return r;
}

TEST(FragmentLanes, RowFormRunsWhereTheTestsComeFirst) {
  const int w = 64, h = 48;
  const std::vector<Vert> scene = randomScene(3, w, h, 12);
  std::vector<glm::vec4> clip;
  std::vector<uint32_t> idx;
  std::atomic<int> rows = 0, samples = 0;
  const FormCounter fs{&rows, &samples};
  struct Vert2 {
    glm::vec4 clip;
    float a, b;
  };
  std::vector<Vert2> verts;
  verts.reserve(scene.size());
  for (const Vert& v : scene)
    verts.push_back({v.clip, v.v[0], v.v[1]});
  struct VP {
    raster::VertexOutput<2> operator()(const Vert2& v) const { return {v.clip, {v.a, v.b}}; }
  };
  testing_support::Target t(w, h);
  raster::PipelineState s;
  s.rasterizer.cull = raster::CullMode::None;
  {
    raster::Device device({.threads = 1});
    device.draw(t.fb, s, std::span<const Vert2>(verts), VP{}, fs);
  }
  EXPECT_GT(rows.load(), 0);
  EXPECT_EQ(samples.load(), 0);

  // A traced pixel's blocks go one sample at a time (the trace records each).
  rows = 0;
  raster::PixelTrace trace(20, 20);
  {
    raster::Device device({.threads = 1, .trace = &trace});
    device.draw(t.fb, s, std::span<const Vert2>(verts), VP{}, fs);
  }
  EXPECT_GT(rows.load(), 0);
  EXPECT_GT(samples.load(), 0);
  EXPECT_LE(samples.load(), 64 * static_cast<int>(verts.size() / 3));

  // An integer target takes integer outputs, which only the sample form has.
  rows = 0, samples = 0;
  raster::ColorSurface ints(w, h, raster::ColorFormat::R32_UINT);
  raster::Framebuffer fb;
  fb.color[0] = &ints;
  {
    raster::Device device({.threads = 1});
    device.draw(fb, s, std::span<const Vert2>(verts), VP{}, fs);
  }
  EXPECT_EQ(rows.load(), 0);
  EXPECT_GT(samples.load(), 0);
}

TEST(FragmentLanes, RowFormGivesTheSampleFormsBitsThroughWholeDraws) {
  const int w = 96, h = 80;  // blocks cut by the target's right and bottom edges: 96 = 12 blocks
  const ShadingTextures tex(w, h, 11);
  const raster::Texture albedo = raster::Texture::tex2D(tex.albedo);
  const raster::Texture v = raster::Texture::tex2D(tex.visibility);
  const raster::Texture direct = raster::Texture::tex2D(tex.direct);
  const shaders::BlinnPhong fs = twoLightProgram(&albedo, &v, &direct);
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    const std::vector<Vert> scene = randomScene(seed, w + 3, h + 5, 30);
    for (bool counters : {false, true}) {
      const DrawResult rows = drawTwice(scene, fs, w + 3, h + 5, counters);
      const DrawResult samples =
          drawTwice(scene, SampleFormOnly<shaders::BlinnPhong>{fs}, w + 3, h + 5, counters);
      ASSERT_EQ(rows.color.size(), samples.color.size());
      size_t differ = 0, shaded = 0;
      for (size_t i = 0; i < rows.color.size(); ++i) {
        differ += !sameFloat(rows.color[i], samples.color[i]);
        shaded += rows.color[i] != 0.0f;
      }
      EXPECT_EQ(differ, 0u) << "seed " << seed;
      EXPECT_GT(shaded, rows.color.size() / 4) << "the draws must shade much of the target";
      EXPECT_EQ(rows.depth, samples.depth) << "seed " << seed;
      EXPECT_EQ(rows.stencil, samples.stencil) << "seed " << seed;
      EXPECT_TRUE(rows.counters == samples.counters) << "seed " << seed;
      if (counters) {
        EXPECT_GT(rows.counters.fragments_depth_bounds, 0u);
        EXPECT_GT(rows.counters.fragments_early_depth, 0u);
        EXPECT_GT(rows.counters.fragments_early_stencil, 0u);
      }
    }
  }
}

// Writes (z, z, z, 1) and counts the calls of each form; kReads is its
// traits' reads_depth, kRows whether it has the row form.
template <bool kReads, bool kRows>
struct DepthProbe {
  static constexpr raster::FragmentTraits traits{.color_targets = 1, .reads_depth = kReads};
  std::atomic<int>* rows;
  std::atomic<int>* samples;
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    ++*samples;
    out.color[0] = glm::vec4(in.z, in.z, in.z, 1.0f);
  }
  void operator()(const raster::FragmentLanes<0>& in,
                  raster::FragmentLanesOutput<1>& out) const requires kRows {
    ++*rows;
    out.color[0] = {in.z, in.z, in.z, raster::simd::splat<f8>(1.0f)};
  }
};

// ConstantColor through its one-sample form only.
struct ConstantSamples {
  static constexpr raster::FragmentTraits traits = shaders::ConstantColor::traits;
  shaders::ConstantColor fs;
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    fs(in, out);
  }
};

// The RGBA32F target after drawing `clip` with fs, colour only unless
// `depth` is given: then depth LESS with writes into it.
template <class FS>
std::vector<float> drawColourOnly(const std::vector<glm::vec4>& clip, const FS& fs, int w, int h,
                                  std::vector<uint32_t>* depth = nullptr) {
  const bool depth_test = depth != nullptr;
  raster::ColorSurface color(w, h, raster::ColorFormat::RGBA32F);
  color.clearColor({0.0f, 0.0f, 0.0f, 0.0f});
  raster::DepthStencilSurface ds(w, h, raster::DepthFormat::D24_UNORM_S8_UINT);
  raster::Framebuffer fb;
  fb.color[0] = &color;
  if (depth_test) fb.depth_stencil = &ds;
  raster::PipelineState s;
  s.rasterizer.cull = raster::CullMode::None;
  s.depth_stencil.depth_test = depth_test;
  s.depth_stencil.depth_write = depth_test;
  s.depth_stencil.depth_func = raster::CompareFunc::Less;
  ds.clear(1.0f, 0);
  raster::Device device({.threads = 2});
  device.draw(fb, s, std::span<const glm::vec4>(clip), shaders::ClipPositionVertex{}, fs);
  std::vector<float> out;
  for (int y = 0; y < h; ++y) {
    const float* row = reinterpret_cast<const float*>(color.row(y));
    out.insert(out.end(), row, row + 4 * w);
    if (depth != nullptr) depth->insert(depth->end(), ds.depthRow(y), ds.depthRow(y) + w);
  }
  return out;
}

TEST(FragmentLanes, ColourOnlyDrawsTakeTheRowFormAndInterpolateDepthOnlyForAReader) {
  const int w = 70, h = 45;
  std::vector<glm::vec4> clip;
  for (const Vert& v : randomScene(5, w, h, 20))
    clip.push_back(v.clip);
  std::atomic<int> rows = 0, samples = 0;
  const std::vector<float> reader_rows =
      drawColourOnly(clip, DepthProbe<true, true>{&rows, &samples}, w, h);
  EXPECT_GT(rows.load(), 0);
  EXPECT_EQ(samples.load(), 0);
  const std::vector<float> reader_samples =
      drawColourOnly(clip, DepthProbe<true, false>{&rows, &samples}, w, h);
  EXPECT_GT(samples.load(), 0);
  size_t shaded = 0, nonzero = 0, differ = 0;
  for (size_t i = 0; i < reader_rows.size(); i += 4) {
    shaded += reader_rows[i + 3] == 1.0f;
    nonzero += reader_rows[i] != 0.0f;
    for (size_t c = 0; c < 4; ++c)
      differ += !sameFloat(reader_rows[i + c], reader_samples[i + c]);
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(shaded, reader_rows.size() / 8);
  EXPECT_GT(nonzero, shaded / 2) << "the scene's depths are mostly not 0";

  // A program that says it never reads z sees +0, while the depth test it
  // draws under still tests and writes the interpolated depth.
  const std::vector<float> blind =
      drawColourOnly(clip, DepthProbe<false, true>{&rows, &samples}, w, h);
  size_t blind_shaded = 0, blind_nonzero = 0;
  for (size_t i = 0; i < blind.size(); i += 4) {
    blind_shaded += blind[i + 3] == 1.0f;
    blind_nonzero += std::bit_cast<uint32_t>(blind[i]) != 0u;
  }
  EXPECT_EQ(blind_shaded, shaded);
  EXPECT_EQ(blind_nonzero, 0u);
  std::vector<uint32_t> reader_depth, blind_depth;
  const std::vector<float> tested =
      drawColourOnly(clip, DepthProbe<true, true>{&rows, &samples}, w, h, &reader_depth);
  const std::vector<float> blind_tested =
      drawColourOnly(clip, DepthProbe<false, true>{&rows, &samples}, w, h, &blind_depth);
  EXPECT_EQ(blind_depth, reader_depth);
  size_t nearer = 0, blind_written_nonzero = 0, alpha_differ = 0;
  for (size_t i = 0; i < tested.size(); i += 4) {
    nearer += tested[i] != reader_rows[i];  // the nearest fragment, not the last
    alpha_differ += tested[i + 3] != blind_tested[i + 3];
    blind_written_nonzero += std::bit_cast<uint32_t>(blind_tested[i]) != 0u;
  }
  EXPECT_GT(nearer, 0u) << "the depth test must decide some of the overlaps";
  EXPECT_EQ(alpha_differ, 0u);
  EXPECT_EQ(blind_written_nonzero, 0u);

  // ConstantColor's row form writes its sample form's bits: -0, NaN, a denormal.
  const shaders::ConstantColor constant{
      glm::vec4(-0.0f, std::numeric_limits<float>::quiet_NaN(), 1e-40f, 0.3f)};
  static_assert(raster::LaneFragmentProgram<shaders::ConstantColor>);
  const std::vector<float> a = drawColourOnly(clip, constant, w, h);
  const std::vector<float> b = drawColourOnly(clip, ConstantSamples{constant}, w, h);
  ASSERT_EQ(a.size(), b.size());
  differ = 0;
  for (size_t i = 0; i < a.size(); ++i)
    differ += std::bit_cast<uint32_t>(a[i]) != std::bit_cast<uint32_t>(b[i]);
  EXPECT_EQ(differ, 0u);
}

// BlinnPhong as it was written on glm before it had a row form (lighting.hpp
// at 8d8b7b9), one sample.
glm::vec4 glmBlinnPhong(const shaders::BlinnPhong& fs, const raster::FragmentInput<8>& in) {
  const glm::vec3 p(in.varyings[0], in.varyings[1], in.varyings[2]);
  glm::vec3 n = glm::normalize(glm::vec3(in.varyings[3], in.varyings[4], in.varyings[5]));
  if (!in.front_facing) n = -n;
  glm::vec3 kd = fs.diffuse;
  if (fs.albedo != nullptr) {
    kd *= glm::vec3(
        raster::sample(*fs.albedo, fs.albedo_sampler, *in.model, in.varyings[6], in.varyings[7]));
  }
  const glm::vec3 e = glm::normalize(fs.eye - p);
  glm::vec3 c = fs.ambient * kd;
  for (int i = 0; i < fs.light_count; ++i) {
    if (fs.direct[i] != nullptr) {
      const glm::vec4 d = fs.direct[i]->fetch(in.x, in.y);
      c += fs.lights[i].radiance * (kd * d.x + fs.specular * d.y);
      continue;
    }
    const float v = fs.visibility[i] != nullptr ? fs.visibility[i]->fetch(in.x, in.y).r : 1.0f;
    if (v == 0.0f) continue;
    const glm::vec3 l = glm::normalize(fs.lights[i].position - p);
    const float ndotl = glm::dot(n, l);
    if (ndotl <= 0.0f) continue;
    const glm::vec3 h = glm::normalize(l + e);
    const float ndoth = glm::max(glm::dot(n, h), 0.0f);
    c += (v * fs.lights[i].radiance) *
         (kd * ndotl + fs.specular * shaders::powInt(ndoth, fs.shininess));
  }
  return glm::vec4(c, 1.0f);
}

TEST(FragmentLanes, BlinnPhongRowsEqualItsGlmFormOnSpecialInputs) {
  const int w = 16, h = 8;
  const ShadingTextures tex(w, h, 5);
  const raster::Texture albedo = raster::Texture::tex2D(tex.albedo);
  const raster::Texture v = raster::Texture::tex2D(tex.visibility);
  const raster::Texture direct = raster::Texture::tex2D(tex.direct);
  const raster::PrecisionModel model = raster::referenceModel();
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Per lane a varying value: zero normals (0/0), -0, denormals, infinities,
  // NaN, huge and tiny magnitudes, normals facing away from every light.
  const float special[] = {0.0f,   -0.0f,  1e-40f, -1e-40f, inf,  -inf, nan,  3e38f,
                           -3e38f, 1e-20f, 0.5f,   -0.75f,  1.0f, 2.0f, -1.0f};
  testing_support::Pcg32 rng(9);
  size_t compared = 0, nan_out = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const bool front = trial % 2 == 0;
    const shaders::BlinnPhong fs =
        twoLightProgram(trial % 3 == 0 ? nullptr : &albedo, &v, trial % 5 == 0 ? nullptr : &direct);
    raster::FragmentLanes<8> rows;
    rows.model = &model;
    rows.x = static_cast<int>(rng.range(0, w - 8));
    rows.y = static_cast<int>(rng.range(0, h - 1));
    rows.mask = static_cast<unsigned>(rng.range(1, 255));
    rows.front_facing = front;
    for (int k = 0; k < 8; ++k) {
      for (int i = 0; i < 8; ++i) {
        rows.varyings[i][k] = rng.range(0, 2) == 0
                                  ? special[rng.range(0, std::size(special) - 1)]
                                  : static_cast<float>(rng.range(-4096, 4096)) / 1024.0f;
      }
    }
    raster::FragmentLanesOutput<1> out;
    fs(rows, out);
    for (int k = 0; k < 8; ++k) {
      if (!(rows.mask & (1u << k))) continue;
      raster::FragmentInput<8> one;
      one.model = &model;
      one.x = rows.x + k;
      one.y = rows.y;
      one.front_facing = front;
      for (int i = 0; i < 8; ++i)
        one.varyings[i] = rows.varyings[i][k];
      raster::FragmentOutput<1> sample_out;
      fs(one, sample_out);
      const glm::vec4 want = glmBlinnPhong(fs, one);
      for (int c = 0; c < 4; ++c) {
        EXPECT_TRUE(sameFloat(out.color[0][c][k], want[c]))
            << "trial " << trial << " lane " << k << " channel " << c << ": " << out.color[0][c][k]
            << " != " << want[c];
        EXPECT_TRUE(sameFloat(sample_out.color[0][c], want[c]))
            << "trial " << trial << " lane " << k << " channel " << c;
        nan_out += std::isnan(want[c]);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 4000u);
  EXPECT_GT(nan_out, 100u) << "the special inputs must reach the output";
}

// The row and sample forms of a program through drawTwice: the same bits.
template <class FS>
void expectRowsAreSamples(const std::vector<Vert>& scene, const FS& rows_fs, const FS& samples_fs,
                          int w, int h) {
  const DrawResult rows = drawTwice(scene, rows_fs, w, h, true);
  const DrawResult samples = drawTwice(scene, SampleFormOnly<FS>{samples_fs}, w, h, true);
  ASSERT_EQ(rows.color.size(), samples.color.size());
  size_t differ = 0;
  for (size_t i = 0; i < rows.color.size(); ++i)
    differ += !sameFloat(rows.color[i], samples.color[i]);
  EXPECT_EQ(differ, 0u);
  EXPECT_TRUE(rows.counters == samples.counters);
  EXPECT_GT(rows.counters.fragments_shaded, static_cast<uint64_t>(w * h / 4));
}

// The per-pixel passes' programs (world positions, wedge02's and ssv03's
// resolves with their clamp counters, the depth copy) have row forms that give the sample
// forms' bits and counts. Their textures are smaller than the target, so
// rows run off the image (fetch gives 0 there), whole rows inside take
// Texture::fetchRedRow8's loads, and partial rows fetch lane by lane.
TEST(FragmentLanes, PerPixelProgramsRowsGiveTheirSampleFormsBitsAndCounts) {
  const int w = 99, h = 85, tw = w - 13, th = h - 6;
  const std::vector<Vert> scene = randomScene(7, w, h, 30);
  expectRowsAreSamples(scene, shaders::WorldPosition{}, shaders::WorldPosition{}, w, h);

  // Light intensities: R16_SINT over [-300, 600] (k = 255), and R32F with
  // NaN, infinities, -0 and a denormal besides.
  testing_support::Pcg32 rng(5);
  raster::ColorSurface li16(tw, th, raster::ColorFormat::R16_SINT);
  raster::ColorSurface li32(tw, th, raster::ColorFormat::R32F);
  const float special[] = {std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(),
                           -0.0f,
                           1e-40f,
                           255.0f};
  for (int y = 0; y < th; ++y) {
    for (int x = 0; x < tw; ++x) {
      const auto i = static_cast<int16_t>(static_cast<int>(rng.range(0, 900)) - 300);
      std::memcpy(li16.row(y) + 2 * x, &i, 2);
      const float f = rng.range(0, 4) == 0 ? special[rng.range(0, 5)] : static_cast<float>(i);
      std::memcpy(li32.row(y) + 4 * x, &f, 4);
    }
  }
  for (const raster::ColorSurface* li : {&li16, &li32}) {
    const raster::Texture source = raster::Texture::tex2D(*li);
    std::array<std::atomic<uint64_t>, shaders::kResolveCounts> row_counts{}, sample_counts{};
    shaders::LightIntensityResolve rows_fs, samples_fs;
    rows_fs.source = samples_fs.source = &source;
    rows_fs.counts = row_counts.data();
    samples_fs.counts = sample_counts.data();
    expectRowsAreSamples(scene, rows_fs, samples_fs, w, h);
    for (int c = 0; c < shaders::kResolveCounts; ++c)
      EXPECT_EQ(row_counts[c].load(), sample_counts[c].load()) << "count " << c;
    EXPECT_GT(row_counts[shaders::kBelowZero].load(), 100u);
    EXPECT_GT(row_counts[shaders::kAboveK].load(), 100u);
    EXPECT_EQ(row_counts[shaders::kNotFinite].load() > 100u, li == &li32);
  }

  // ssv03's resolve: carry-packed RGBA8 targets (random bytes, so V leaves
  // [0, 1] both ways), and float targets with the special values.
  raster::ColorSurface inner8(tw, th), outer8(tw, th);
  raster::ColorSurface inner32(tw, th, raster::ColorFormat::RGBA32F),
      outer32(tw, th, raster::ColorFormat::RGBA32F);
  for (int y = 0; y < th; ++y) {
    for (int x = 0; x < 4 * tw; ++x) {
      inner8.row(y)[x] = static_cast<uint8_t>(rng.range(0, 255));
      outer8.row(y)[x] = static_cast<uint8_t>(rng.range(0, 255));
      const float a = rng.range(0, 4) == 0 ? special[rng.range(0, 5)]
                                           : static_cast<float>(rng.range(0, 64)) / 32.0f;
      const float b = static_cast<float>(rng.range(0, 64)) / 32.0f;
      std::memcpy(inner32.row(y) + 4 * x, &a, 4);
      std::memcpy(outer32.row(y) + 4 * x, &b, 4);
    }
  }
  for (bool packed : {true, false}) {
    const raster::Texture inner = raster::Texture::tex2D(packed ? inner8 : inner32);
    const raster::Texture outer = raster::Texture::tex2D(packed ? outer8 : outer32);
    std::array<std::atomic<uint64_t>, shaders::kSsvResolveCounts> row_counts{}, sample_counts{};
    shaders::SsvResolve rows_fs, samples_fs;
    rows_fs.inner = samples_fs.inner = &inner;
    rows_fs.outer = samples_fs.outer = &outer;
    rows_fs.decode.packed = samples_fs.decode.packed = packed;
    rows_fs.counts = row_counts.data();
    samples_fs.counts = sample_counts.data();
    expectRowsAreSamples(scene, rows_fs, samples_fs, w, h);
    for (int c = 0; c < shaders::kSsvResolveCounts; ++c)
      EXPECT_EQ(row_counts[c].load(), sample_counts[c].load()) << "count " << c;
    EXPECT_GT(row_counts[shaders::kSsvBelowZero].load(), 100u);
    EXPECT_GT(row_counts[shaders::kSsvAboveOne].load(), 100u);
    EXPECT_EQ(row_counts[shaders::kSsvNotFinite].load() > 100u, !packed);
  }

  // The depth copy, from D24 and D32F depth textures, scaled.
  for (raster::DepthFormat f :
       {raster::DepthFormat::D24_UNORM_S8_UINT, raster::DepthFormat::D32_FLOAT_S8_UINT}) {
    raster::DepthStencilSurface depth(tw, th, f);
    depth.clear(0.5f, 0);
    raster::Framebuffer fb;
    fb.depth_stencil = &depth;
    raster::PipelineState s;
    s.rasterizer.cull = raster::CullMode::None;
    s.depth_stencil.depth_test = true;
    s.depth_stencil.depth_write = true;
    s.depth_stencil.depth_func = raster::CompareFunc::Always;
    raster::Device device({.threads = 1});
    device.draw(fb, s, std::span<const Vert>(scene), VertProgram{}, raster::NullFragment{});
    const raster::Texture source = raster::Texture::depth2D(depth);
    shaders::CopyTexel fs;
    fs.source = &source;
    fs.scale = 3.0f;
    expectRowsAreSamples(scene, fs, fs, w, h);
  }
}

// lanes.hpp's operations at their edges, each lane against the float form
// and against the value glm's rule gives, by hand.
TEST(FragmentLanes, LaneOperationsEqualTheScalarOnesAtTheirEdges) {
  namespace lanes = shaders::lanes;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const f8 x = {-0.0f, 0.0f, nan, 1.0f, -inf, 1e-40f, -1e-40f, 2.0f};
  const f8 y = {0.0f, -0.0f, 1.0f, nan, 0.0f, 0.0f, -0.0f, 2.0f};
  // glm's max: x < y ? y : x, so max(-0, +0) = -0 and max(1, NaN) = 1.
  const float want_max[8] = {-0.0f, 0.0f, nan, 1.0f, 0.0f, 1e-40f, -0.0f, 2.0f};
  const f8 m = lanes::max(x, y);
  // A broadcast keeps -0 (the vector-plus-scalar idiom would give +0).
  const f8 minus_zero = lanes::broadcast<f8>(-0.0f);
  const f8 root = lanes::sqrt(x);
  const unsigned active = raster::simd::bitsOf(lanes::andNot(x == x, x <= 0.0f));
  for (int k = 0; k < 8; ++k) {
    EXPECT_TRUE(sameFloat(m[k], want_max[k])) << "max, lane " << k;
    EXPECT_TRUE(sameFloat(m[k], lanes::max(x[k], y[k]))) << "max, lane " << k;
    EXPECT_TRUE(sameFloat(root[k], std::sqrt(x[k]))) << "sqrt, lane " << k;
    EXPECT_EQ(std::bit_cast<uint32_t>(minus_zero[k]), 0x80000000u);
    EXPECT_EQ((active >> k) & 1u, lanes::andNot(x[k] == x[k], x[k] <= 0.0f) ? 1u : 0u)
        << "andNot, lane " << k;
  }
  // Not NaN and not <= 0: 1, 1e-40 and 2 (lanes 3, 5, 7).
  EXPECT_EQ(active, 0b10101000u);

  // clamp is std::clamp's order (NaN passes, -0 stays -0 inside [-0, 1] as
  // std::clamp keeps it); notFinite is !std::isfinite.
  const f8 c = {nan, -inf, inf, -0.0f, 1e-40f, 1.0f, 3.0e38f, 0.5f};
  const float want_clamp[8] = {nan, 0.0f, 1.0f, -0.0f, 1e-40f, 1.0f, 1.0f, 0.5f};
  const f8 clamped = lanes::clamp(c, 0.0f, 1.0f);
  const unsigned not_finite = raster::simd::bitsOf(lanes::notFinite(c));
  for (int k = 0; k < 8; ++k) {
    EXPECT_TRUE(sameFloat(clamped[k], want_clamp[k])) << "clamp, lane " << k;
    EXPECT_TRUE(sameFloat(clamped[k], std::clamp(c[k], 0.0f, 1.0f))) << "clamp, lane " << k;
    EXPECT_EQ((not_finite >> k) & 1u, lanes::notFinite(c[k]) ? 1u : 0u) << "notFinite, lane " << k;
  }
  EXPECT_EQ(not_finite, 0b00000111u);

  // countWhere adds the shaded lanes where the mask holds, in one add.
  std::atomic<uint64_t> counter = 0;
  raster::FragmentLanes<0> row;
  row.mask = 0b01101101u;
  lanes::countWhere(counter, row, lanes::notFinite(c));  // lanes 0 and 2 are shaded
  EXPECT_EQ(counter.load(), 2u);
  lanes::countWhere(counter, raster::FragmentInput<0>{}, true);
  EXPECT_EQ(counter.load(), 3u);
  EXPECT_EQ(std::bit_cast<uint32_t>(root[5]), std::bit_cast<uint32_t>(std::sqrt(1e-40f)));
}

}  // namespace
