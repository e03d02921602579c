// bench_raster: fill-rate cases of raster at 1024 x 1024, and llvmpipe
// (through OSMesa) doing the same work in the same process. items_per_second
// is fragments per second. llvmpipe's thread count is LP_NUM_THREADS, fixed
// when its screen is created, so bench/run_fill.sh runs this binary once per
// thread count; penumbra's cases take the count as their argument.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "pipeline/bunny_plane.hpp"
#include "raster/device.hpp"
#include "shaders_cpp/basic.hpp"
#include "tests/support/osmesa_peer.hpp"

namespace {

constexpr int kSize = 1024;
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
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_func = raster::CompareFunc::Less;
  s.depth_stencil.stencil_test = true;
  s.depth_stencil.front.pass = raster::StencilOp::IncrWrap;
  s.depth_stencil.back.pass = raster::StencilOp::DecrWrap;
  s.color_write_mask[0] = 0;
  return s;
}

const pipeline::BunnyPlaneScene& scene() {
  static const pipeline::BunnyPlaneScene s = pipeline::makeBunnyPlane(kSize, kSize);
  return s;
}

raster::PipelineState prepassState() {
  raster::PipelineState s = depthOnlyState();
  return s;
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
    for (int q = 0; q < kQuads; ++q) {
      d.draw(fb, s, std::span<const glm::vec4>(quads.clip),
             std::span<const uint32_t>(quads.indices).subspan(static_cast<size_t>(q) * 6, 6),
             shaders::ClipPositionVertex{}, raster::NullFragment{});
    }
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

}  // namespace

int main(int argc, char** argv) {
  const char* lp = std::getenv("LP_NUM_THREADS");
  const std::string lp_threads = lp ? lp : "default";
  for (int t : {1, 2}) {
    benchmark::RegisterBenchmark("fill/depth_only/penumbra", penumbraDepthOnly)
        ->Arg(t)
        ->ArgName("threads")
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("fill/stencil_two_sided/penumbra", penumbraStencil)
        ->Arg(t)
        ->ArgName("threads")
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::RegisterBenchmark(("fill/depth_only/llvmpipe/threads:" + lp_threads).c_str(),
                               llvmpipeDepthOnly)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("fill/stencil_two_sided/llvmpipe/threads:" + lp_threads).c_str(),
                               llvmpipeStencil)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
