// bench_raster: fill-rate and frame-pass cases of raster at 1024 x 1024, and
// llvmpipe (through OSMesa) doing the same work in the same process.
// items_per_second is fragments per second, triangles for
// frame/prepass_bunny; memory/first_touch measures the machine, not raster.
// llvmpipe's thread count is LP_NUM_THREADS, fixed when its screen is
// created, so bench/run_fill.sh runs this binary once per thread count;
// penumbra's cases take the count as their argument. A peer's context is
// current from its construction on: a case that shares llvmpipe() must run
// before any case that constructs its own.
#include <benchmark/benchmark.h>

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bench/receiver_passes.hpp"
#include "bench/resolve_textured.hpp"
#include "bench/shade_quad.hpp"
#include "bench/umbra_counts.hpp"
#include "bench/wedge_pass.hpp"
#include "pipeline/scene/bunny_plane.hpp"
#include "raster/device.hpp"
#include "raster/fragment_lanes.hpp"
#include "raster/plane_memory.hpp"
#include "raster/sample_lanes.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/lighting.hpp"
#include "tests/support/osmesa_peer.hpp"

namespace {

using bench::kTextureSize;
using bench::resolveTexels;
using bench::ShadeQuad;

constexpr int kSize = 1024;
static_assert(bench::kResolveSize == kSize, "resolve_textured counts kSize x kSize fragments");
constexpr int kQuads = 64;

// 64 full-screen quads, each nearer than the last so every fragment passes LESS.
struct FullScreenQuads {
  std::vector<glm::vec4> clip;
  std::vector<uint32_t> indices;  // all quads (the peer draws them one call each)
  FullScreenQuads() {
    for (int q = 0; q < kQuads; ++q) {
      const float z = 0.9f - 0.02f * static_cast<float>(q);
      const uint32_t b = static_cast<uint32_t>(clip.size());
      clip.insert(clip.end(), {{-1, -1, z, 1}, {1, -1, z, 1}, {1, 1, z, 1}, {-1, 1, z, 1}});
      indices.insert(indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
    }
  }
};

raster::PipelineState depthOnlyState() {
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = true;
  s.depth_stencil.depth_func = raster::CompareFunc::Less;
  s.color_write_mask[0] = 0;
  return s;
}

raster::PipelineState stencilState() {
  return pipeline::zpassShadowVolumeState(false);
}

const pipeline::BunnyPlaneScene& scene() {
  static const pipeline::BunnyPlaneScene s = pipeline::makeBunnyPlane(kSize, kSize);
  return s;
}

raster::PipelineState prepassState() {
  return pipeline::depthPrepassState(false);
}

// Fragments the shadow-volume pass rasterizes (the same for both renderers,
// whose coverage matches): the figure items_per_second counts.
uint64_t stencilPassFragments() {
  raster::Device d({.threads = 1, .counters = true});
  raster::DepthStencilSurface ds(kSize, kSize, raster::DepthFormat::D24_UNORM_S8_UINT);
  raster::Framebuffer fb;
  fb.depth_stencil = &ds;
  return d
      .draw(fb, stencilState(), std::span<const glm::vec4>(scene().shadow_quads.clip),
            std::span<const uint32_t>(scene().shadow_quads.indices), shaders::ClipPositionVertex{},
            raster::NullFragment{})
      .fragments_rasterized;
}

void penumbraDepthOnly(benchmark::State& state) {
  static const FullScreenQuads quads;
  raster::Device d({.threads = static_cast<int>(state.range(0))});
  raster::DepthStencilSurface ds(kSize, kSize, raster::DepthFormat::D24_UNORM_S8_UINT);
  raster::Framebuffer fb;
  fb.depth_stencil = &ds;
  const raster::PipelineState s = depthOnlyState();
  for (auto _ : state) {
    ds.clearDepth(1.0f);
    d.beginBatch();  // like llvmpipe, run all 64 draws tile by tile
    for (int q = 0; q < kQuads; ++q) {
      d.draw(fb, s, std::span<const glm::vec4>(quads.clip),
             std::span<const uint32_t>(quads.indices).subspan(static_cast<size_t>(q) * 6, 6),
             shaders::ClipPositionVertex{}, raster::NullFragment{});
    }
    d.submitBatch();
  }
  state.SetItemsProcessed(state.iterations() * kQuads * int64_t{kSize} * kSize);
}

void penumbraStencil(benchmark::State& state) {
  raster::Device d({.threads = static_cast<int>(state.range(0))});
  raster::DepthStencilSurface ds(kSize, kSize, raster::DepthFormat::D24_UNORM_S8_UINT);
  ds.clear(1.0f, 0);
  raster::Framebuffer fb;
  fb.depth_stencil = &ds;
  for (const pipeline::ClipMesh* m : {&scene().bunny, &scene().ground}) {
    d.draw(fb, prepassState(), std::span<const glm::vec4>(m->clip),
           std::span<const uint32_t>(m->indices), shaders::ClipPositionVertex{},
           raster::NullFragment{});
  }
  const raster::PipelineState s = stencilState();
  for (auto _ : state) {
    d.draw(fb, s, std::span<const glm::vec4>(scene().shadow_quads.clip),
           std::span<const uint32_t>(scene().shadow_quads.indices), shaders::ClipPositionVertex{},
           raster::NullFragment{});
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(stencilPassFragments()));
}

peer::OsMesaPeer& llvmpipe() {
  static peer::OsMesaPeer gl(kSize, kSize);
  return gl;
}

void llvmpipeDepthOnly(benchmark::State& state) {
  static const FullScreenQuads quads;
  peer::OsMesaPeer& gl = llvmpipe();
  const raster::PipelineState s = depthOnlyState();
  const uint8_t black[4] = {0, 0, 0, 0};
  for (auto _ : state) {
    gl.clear(black, 1.0f, 0);
    for (int q = 0; q < kQuads; ++q) {
      gl.draw(s, quads.clip, {},
              std::span<const uint32_t>(quads.indices).subspan(static_cast<size_t>(q) * 6, 6));
    }
    gl.finish();
  }
  state.SetItemsProcessed(state.iterations() * kQuads * int64_t{kSize} * kSize);
}

void llvmpipeStencil(benchmark::State& state) {
  peer::OsMesaPeer& gl = llvmpipe();
  const uint8_t black[4] = {0, 0, 0, 0};
  gl.clear(black, 1.0f, 0);
  for (const pipeline::ClipMesh* m : {&scene().bunny, &scene().ground})
    gl.draw(prepassState(), m->clip, {}, m->indices);
  gl.finish();
  const raster::PipelineState s = stencilState();
  for (auto _ : state) {
    gl.draw(s, scene().shadow_quads.clip, {}, scene().shadow_quads.indices);
    gl.finish();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(stencilPassFragments()));
}

// --- frame/prepass_bunny: the default scene's depth prepass (SCENE.md pass
// A: bunny and ground, 3,676 triangles, most of them a few pixels), the depth
// cleared and both objects drawn each frame. Setup-bound; items are triangles.

int64_t prepassTriangles() {
  return static_cast<int64_t>(scene().bunny.indices.size() + scene().ground.indices.size()) / 3;
}

void penumbraPrepass(benchmark::State& state) {
  raster::Device d({.threads = static_cast<int>(state.range(0))});
  raster::DepthStencilSurface ds(kSize, kSize, raster::DepthFormat::D24_UNORM_S8_UINT);
  raster::Framebuffer fb;
  fb.depth_stencil = &ds;
  const raster::PipelineState s = prepassState();
  for (auto _ : state) {
    ds.clear(1.0f, 0);
    d.beginBatch();  // as the frame draws it (pipeline::drawDepthPrepass in one batch)
    for (const pipeline::ClipMesh* m : {&scene().bunny, &scene().ground}) {
      d.draw(fb, s, std::span<const glm::vec4>(m->clip), std::span<const uint32_t>(m->indices),
             shaders::ClipPositionVertex{}, raster::NullFragment{});
    }
    d.submitBatch();
  }
  state.SetItemsProcessed(state.iterations() * prepassTriangles());
}

void llvmpipePrepass(benchmark::State& state) {
  peer::OsMesaPeer gl(kSize, kSize);  // its own context, current from here on
  const raster::PipelineState s = prepassState();
  const uint8_t black[4] = {0, 0, 0, 0};
  for (auto _ : state) {
    gl.clear(black, 1.0f, 0);
    for (const pipeline::ClipMesh* m : {&scene().bunny, &scene().ground})
      gl.draw(s, m->clip, {}, m->indices);
    gl.finish();
  }
  state.SetItemsProcessed(state.iterations() * prepassTriangles());
}

// --- frame/shade_blinn_phong: the shading pass's program (shaders::BlinnPhong:
// 8 perspective-correct varyings, one light, one R32F V fetch at the pixel,
// shininess 32) over a full-screen quad whose corners have different w, into
// RGBA8 without depth or blending; llvmpipe runs a GLSL 1.20 program of the
// same arithmetic with the varyings in gl_TexCoord[0..1]. Items are fragments.

// V with exact zeros (skipped lights) and values between.
std::vector<float> shadeVisibility() {
  std::vector<float> v(static_cast<size_t>(kSize) * kSize);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x)
      v[static_cast<size_t>(y) * kSize + x] = static_cast<float>((7 * x + 13 * y) % 17) / 16.0f;
  }
  return v;
}

shaders::BlinnPhong shadeProgram(const raster::Texture* v) {
  shaders::BlinnPhong fs;
  fs.eye = {0.0f, 1.5f, 3.5f};
  fs.ambient = glm::vec3(0.15f);
  fs.diffuse = {0.9f, 0.85f, 0.8f};
  fs.specular = glm::vec3(0.3f);
  fs.shininess = 32;
  fs.light_count = 1;
  fs.lights[0] = {{1.5f, 3.0f, 1.0f}, glm::vec3(1.0f)};
  fs.visibility[0] = v;
  return fs;
}

constexpr const char* kBlinnPhongGlsl = R"(#version 120
uniform sampler2D v_tex;
uniform float inv_size;
void main() {
  const vec3 eye = vec3(0.0, 1.5, 3.5), light = vec3(1.5, 3.0, 1.0);
  const vec3 kd = vec3(0.9, 0.85, 0.8), ks = vec3(0.3);
  vec3 p = gl_TexCoord[0].xyz;
  vec3 n = normalize(gl_TexCoord[1].xyz);
  if (!gl_FrontFacing) n = -n;
  vec3 e = normalize(eye - p);
  vec3 c = vec3(0.15) * kd;
  float v = texture2D(v_tex, gl_FragCoord.xy * inv_size).r;
  if (v != 0.0) {
    vec3 l = normalize(light - p);
    float ndotl = dot(n, l);
    if (ndotl > 0.0) {
      vec3 h = normalize(l + e);
      float s = max(dot(n, h), 0.0);
      s *= s; s *= s; s *= s; s *= s; s *= s;
      c += v * (kd * ndotl + ks * s);
    }
  }
  gl_FragColor = vec4(c, 1.0);
}
)";

void penumbraShade(benchmark::State& state) {
  static const ShadeQuad quad;
  raster::Device d({.threads = static_cast<int>(state.range(0))});
  raster::ColorSurface v(kSize, kSize, raster::ColorFormat::R32F);
  const std::vector<float> values = shadeVisibility();
  for (int y = 0; y < kSize; ++y)
    std::memcpy(v.row(y), values.data() + static_cast<size_t>(y) * kSize, kSize * sizeof(float));
  const raster::Texture v_texture = raster::Texture::tex2D(v);
  raster::ColorSurface lit(kSize, kSize, raster::ColorFormat::RGBA8_UNORM);
  raster::Framebuffer fb;
  fb.color[0] = &lit;
  const raster::PipelineState s;
  const shaders::BlinnPhong fs = shadeProgram(&v_texture);
  for (auto _ : state) {
    d.draw(fb, s, std::span<const shaders::LitVertex>(quad.vertices),
           std::span<const uint32_t>(quad.indices), shaders::LitVertexProgram{}, fs);
  }
  if (lit.row(kSize / 2)[4 * (kSize / 2)] == 0) state.SkipWithError("the quad was not shaded");
  state.SetItemsProcessed(state.iterations() * int64_t{kSize} * kSize);
}

void llvmpipeShade(benchmark::State& state) {
  static const ShadeQuad quad;
  peer::OsMesaPeer gl(kSize, kSize);
  std::vector<float> rgba;
  for (const float x : shadeVisibility())
    rgba.insert(rgba.end(), {x, 0.0f, 0.0f, 1.0f});
  gl.useTexture(kSize, kSize, std::span<const float>(rgba), false);
  gl.useFragmentProgram(kBlinnPhongGlsl);
  gl.setUniform("inv_size", 1.0f / static_cast<float>(kSize));
  const raster::PipelineState s;
  for (auto _ : state) {
    gl.draw(s, quad.clip, {}, quad.indices, quad.world, quad.normal);
    gl.finish();
  }
  // Every pixel has the ambient term at least (0.135 in red, byte 34).
  const std::vector<uint8_t> px = gl.readColor();
  if (*std::min_element(px.begin(), px.end()) < 30) state.SkipWithError("llvmpipe shaded nothing");
  state.SetItemsProcessed(state.iterations() * int64_t{kSize} * kSize);
}

// --- frame/resolve_textured (bench/resolve_textured.hpp): llvmpipe runs the
// GLSL program of the same arithmetic. penumbra runs it under the reference
// model (WeightedSum in float: the frames' default) and under the llvmpipe
// preset (FixedPoint8 on the bytes, llvmpipe's own filter), whose image the
// llvmpipe case compares with its own.

constexpr const char* kResolveTexturedGlsl = R"(#version 120
uniform sampler2D light_tex;
uniform sampler2D albedo_tex;
void main() {
  vec2 uv = gl_TexCoord[0].xy;
  gl_FragColor = texture2D(light_tex, uv) * texture2D(albedo_tex, uv);
}
)";

// The intro of bench/resolve_textured.hpp says what is drawn.
void penumbraResolveTextured(benchmark::State& state, const raster::PrecisionModel& model) {
  bench::ResolveTexturedPass pass;
  raster::Device d({.threads = static_cast<int>(state.range(0)), .precision = model});
  for (auto _ : state)
    pass.draw(d);
  if (!pass.drew()) state.SkipWithError("the quad was not drawn");
  state.SetItemsProcessed(state.iterations() * int64_t{kSize} * kSize);
}

// llvmpipe's image against penumbra's under the llvmpipe preset: the
// filters' arithmetic is the same, the texture coordinates are each side's
// own perspective interpolation, so a pixel whose coordinate crosses a
// 1/256-texel step differs by the step's share of its texels' difference.
void reportResolveAgreement(benchmark::State& state, const std::vector<uint8_t>& theirs) {
  bench::ResolveTexturedPass pass;
  raster::Device d({.threads = 1, .precision = raster::llvmpipeModel()});
  pass.draw(d);
  int64_t off = 0;
  int largest = 0;
  for (int y = 0; y < kSize; ++y) {
    const uint8_t* ours = pass.target().row(y);
    const uint8_t* row = theirs.data() + static_cast<size_t>(y) * kSize * 4;
    for (int x = 0; x < kSize; ++x) {
      int pixel_largest = 0;
      for (int c = 0; c < 4; ++c)
        pixel_largest = std::max(pixel_largest, std::abs(ours[4 * x + c] - row[4 * x + c]));
      off += pixel_largest != 0 ? 1 : 0;
      largest = std::max(largest, pixel_largest);
    }
  }
  state.counters["pixels_off_llvmpipe_preset"] = static_cast<double>(off);
  state.counters["largest_byte_difference"] = largest;
}

void llvmpipeResolveTextured(benchmark::State& state) {
  static const ShadeQuad quad;
  peer::OsMesaPeer gl(kSize, kSize);
  gl.useFragmentProgram(kResolveTexturedGlsl);
  for (int k = 0; k < 2; ++k) {
    const std::vector<uint8_t> texels = resolveTexels(k);
    gl.useTexture(kTextureSize, kTextureSize, std::span<const uint8_t>(texels), true, k);
  }
  gl.setSampler("light_tex", 0);
  gl.setSampler("albedo_tex", 1);
  std::vector<glm::vec4> uv;
  for (const shaders::LitVertex& v : quad.vertices)
    uv.emplace_back(v.uv, 0.0f, 1.0f);
  const raster::PipelineState s;
  for (auto _ : state) {
    gl.draw(s, quad.clip, {}, quad.indices, uv);
    gl.finish();
  }
  const std::vector<uint8_t> px = gl.readColor();
  if (*std::max_element(px.begin(), px.end()) == 0) state.SkipWithError("llvmpipe drew nothing");
  reportResolveAgreement(state, px);
  state.SetItemsProcessed(state.iterations() * int64_t{kSize} * kSize);
}

// --- memory/first_touch: what a frame pays for memory it touches for the
// first time (64 MiB mapped, written once, unmapped), on 4 KiB pages and on
// 2 MiB pages (MADV_HUGEPAGE, as raster's planes are); items are bytes.

void firstTouch(benchmark::State& state, bool huge) {
  constexpr size_t kBytes = size_t{64} << 20;
  for (auto _ : state) {
    const size_t span = kBytes + raster::kHugePageBytes;
    void* raw = mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) {
      state.SkipWithError("mmap failed");
      break;
    }
    const size_t head =
        (raster::kHugePageBytes - reinterpret_cast<uintptr_t>(raw) % raster::kHugePageBytes) %
        raster::kHugePageBytes;
    char* p = static_cast<char*>(raw) + head;
    if (huge) (void)madvise(p, kBytes, MADV_HUGEPAGE);
    std::memset(p, 1, kBytes);
    benchmark::DoNotOptimize(p[kBytes - 1]);
    munmap(raw, span);
  }
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(kBytes));
}

// --- blending: 64 full-screen quads, ONE/ONE, into RGBA8, RGBA32F, 4 x RGBA32F.

struct ConstantMrt4 {
  static constexpr raster::FragmentTraits traits{.color_targets = 4, .reads_depth = false};
  glm::vec4 color{0.001f, 0.002f, 0.003f, 0.004f};
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<4>& out) const {
    for (int t = 0; t < 4; ++t)
      out.color[t] = color;
  }
  // The row form, as shaders::ConstantColor's.
  void operator()(const raster::FragmentLanes<0>&, raster::FragmentLanesOutput<4>& out) const {
    for (int t = 0; t < 4; ++t)
      for (int c = 0; c < 4; ++c)
        out.color[t][c] = raster::simd::splat<raster::simd::f8>(color[c]);
  }
};

raster::PipelineState additiveState(int targets) {
  raster::PipelineState s;
  for (int t = 0; t < targets; ++t) {
    s.blend[t] = raster::BlendState::additive();
  }
  return s;
}

template <class FS>
void penumbraBlend(benchmark::State& state, raster::ColorFormat format, int targets, const FS& fs) {
  static const FullScreenQuads quads;
  raster::Device d({.threads = static_cast<int>(state.range(0))});
  std::vector<std::unique_ptr<raster::ColorSurface>> surfaces;
  raster::Framebuffer fb;
  for (int t = 0; t < targets; ++t) {
    surfaces.push_back(std::make_unique<raster::ColorSurface>(kSize, kSize, format));
    fb.color[t] = surfaces.back().get();
  }
  const raster::PipelineState s = additiveState(targets);
  for (auto _ : state) {
    for (auto& surface : surfaces)
      surface->clearColor(glm::vec4(0.0f));
    d.beginBatch();  // like llvmpipe, run all 64 draws tile by tile
    for (int q = 0; q < kQuads; ++q) {
      d.draw(fb, s, std::span<const glm::vec4>(quads.clip),
             std::span<const uint32_t>(quads.indices).subspan(static_cast<size_t>(q) * 6, 6),
             shaders::ClipPositionVertex{}, fs);
    }
    d.submitBatch();
  }
  state.SetItemsProcessed(state.iterations() * kQuads * int64_t{kSize} * kSize);
}

void llvmpipeBlend(benchmark::State& state, int float_targets) {
  static const FullScreenQuads quads;
  peer::OsMesaPeer gl(kSize, kSize);
  if (float_targets > 0) gl.useFloatTarget(float_targets);
  const raster::PipelineState s = additiveState(1);  // the peer applies target 0's state to all
  const std::vector<glm::vec4> colors(quads.clip.size(), glm::vec4(0.001f, 0.002f, 0.003f, 0.004f));
  const uint8_t black[4] = {0, 0, 0, 0};
  for (auto _ : state) {
    gl.clear(black, 1.0f, 0);
    for (int q = 0; q < kQuads; ++q) {
      gl.draw(s, quads.clip, colors,
              std::span<const uint32_t>(quads.indices).subspan(static_cast<size_t>(q) * 6, 6));
    }
    gl.finish();
  }
  state.SetItemsProcessed(state.iterations() * kQuads * int64_t{kSize} * kSize);
}

}  // namespace

int main(int argc, char** argv) {
  const char* lp = std::getenv("LP_NUM_THREADS");
  const std::string lp_threads = lp ? lp : "default";
  auto ours = [](const char* name, auto fn, int threads) {
    benchmark::RegisterBenchmark(name, fn)->Arg(threads)->ArgName("threads")->UseRealTime()->Unit(
        benchmark::kMillisecond);
  };
  auto peer = [&](const std::string& name, auto fn) {
    benchmark::RegisterBenchmark((name + "/llvmpipe/threads:" + lp_threads).c_str(), fn)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  };
  const shaders::ConstantColor small{glm::vec4(0.001f, 0.002f, 0.003f, 0.004f)};
  for (int t : {1, 2}) {
    ours("fill/depth_only/penumbra", penumbraDepthOnly, t);
    ours("fill/stencil_two_sided/penumbra", penumbraStencil, t);
    ours(
        "fill/blend_rgba8_add/penumbra",
        [=](benchmark::State& s) { penumbraBlend(s, raster::ColorFormat::RGBA8_UNORM, 1, small); },
        t);
    ours(
        "fill/blend_rgba32f_add/penumbra",
        [=](benchmark::State& s) { penumbraBlend(s, raster::ColorFormat::RGBA32F, 1, small); }, t);
    ours(
        "fill/mrt4_rgba32f_add/penumbra",
        [](benchmark::State& s) {
          penumbraBlend(s, raster::ColorFormat::RGBA32F, 4, ConstantMrt4{});
        },
        t);
    ours("frame/prepass_bunny/penumbra", penumbraPrepass, t);
    ours("frame/shade_blinn_phong/penumbra", penumbraShade, t);
    ours(
        "frame/resolve_textured/penumbra",
        [](benchmark::State& s) { penumbraResolveTextured(s, raster::referenceModel()); }, t);
    ours(
        "frame/resolve_textured/penumbra_llvmpipe_preset",
        [](benchmark::State& s) { penumbraResolveTextured(s, raster::llvmpipeModel()); }, t);
    ours("frame/wedge_pass/penumbra", bench::penumbraWedgePass, t);
    ours("frame/receiver_positions/penumbra", bench::penumbraReceiverPositions, t);
    ours("frame/li_resolve/penumbra", bench::penumbraLiResolve, t);
    ours("frame/depth_copy/penumbra", bench::penumbraDepthCopy, t);
    ours("frame/umbra_counts/penumbra", bench::penumbraUmbraCounts, t);
  }
  benchmark::RegisterBenchmark("memory/first_touch/4k_pages",
                               [](benchmark::State& s) { firstTouch(s, false); })
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("memory/first_touch/2m_pages",
                               [](benchmark::State& s) { firstTouch(s, true); })
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  peer("fill/depth_only", llvmpipeDepthOnly);
  peer("fill/stencil_two_sided", llvmpipeStencil);
  peer("fill/blend_rgba8_add", [](benchmark::State& s) { llvmpipeBlend(s, 0); });
  peer("fill/blend_rgba32f_add", [](benchmark::State& s) { llvmpipeBlend(s, 1); });
  peer("fill/mrt4_rgba32f_add", [](benchmark::State& s) { llvmpipeBlend(s, 4); });
  peer("frame/prepass_bunny", llvmpipePrepass);
  peer("frame/shade_blinn_phong", llvmpipeShade);
  peer("frame/resolve_textured", llvmpipeResolveTextured);
  peer("frame/wedge_pass", bench::llvmpipeWedgePass);
  peer("frame/receiver_positions", bench::llvmpipeReceiverPositions);
  peer("frame/li_resolve", bench::llvmpipeLiResolve);
  peer("frame/depth_copy", bench::llvmpipeDepthCopy);
  peer("frame/umbra_counts", bench::llvmpipeUmbraCounts);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
