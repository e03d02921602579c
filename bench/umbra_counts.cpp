#include "bench/umbra_counts.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "pipeline/passes/pass_states.hpp"
#include "pipeline/scene/bunny_plane.hpp"
#include "raster/device.hpp"
#include "shaders_cpp/basic.hpp"
#include "tests/support/osmesa_peer.hpp"

namespace bench {

namespace {

constexpr int kCountsSize = 512;

const pipeline::BunnyPlaneScene& countsScene() {
  static const pipeline::BunnyPlaneScene s = pipeline::makeBunnyPlane(kCountsSize, kCountsSize);
  return s;
}

// The count each face adds: digit 7 (3 data bits) in every channel.
shaders::ConstantColor countColor() {
  return shaders::ConstantColor{glm::vec4(7.0f / 255.0f)};
}

// Side 0 (front faces, entering) into the outer target, side 1 into the inner.
raster::PipelineState sideState(int side) {
  raster::PipelineState s =
      pipeline::additiveFacesPass(raster::CompareFunc::Less, raster::CullMode::None);
  s.rasterizer.cull = side == 0 ? raster::CullMode::Back : raster::CullMode::Front;
  return s;
}

struct PenumbraCounts {
  raster::Device device;
  raster::DepthStencilSurface ds{kCountsSize, kCountsSize, raster::DepthFormat::D24_UNORM_S8_UINT};
  std::array<raster::ColorSurface, 2> targets{raster::ColorSurface(kCountsSize, kCountsSize),
                                              raster::ColorSurface(kCountsSize, kCountsSize)};

  explicit PenumbraCounts(int threads, bool counters = false)
      : device({.threads = threads, .counters = counters}) {
    ds.clear(1.0f, 0);
    raster::Framebuffer fb;
    fb.depth_stencil = &ds;
    const raster::PipelineState prepass = pipeline::depthPrepassState(false);
    for (const pipeline::ClipMesh* m : {&countsScene().bunny, &countsScene().ground}) {
      device.draw(fb, prepass, std::span<const glm::vec4>(m->clip),
                  std::span<const uint32_t>(m->indices), shaders::ClipPositionVertex{},
                  raster::NullFragment{});
    }
  }

  raster::DrawCounters run() {
    const pipeline::ClipMesh& quads = countsScene().shadow_quads;
    raster::BatchScope batch(device);
    for (int side = 0; side < 2; ++side) {
      targets[side].clear({0, 0, 0, 0});
      raster::Framebuffer fb;
      fb.color[0] = &targets[side];
      fb.depth_stencil = &ds;
      device.draw(fb, sideState(side), std::span<const glm::vec4>(quads.clip),
                  std::span<const uint32_t>(quads.indices), shaders::ClipPositionVertex{},
                  countColor());
    }
    return batch.submit();
  }
};

}  // namespace

void penumbraUmbraCounts(benchmark::State& state) {
  PenumbraCounts counts(static_cast<int>(state.range(0)));
  for (auto _ : state)
    counts.run();
  const raster::DrawCounters c = PenumbraCounts(1, true).run();
  state.counters["fragments_written"] = static_cast<double>(c.fragments_written);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(c.fragments_rasterized));
}

void llvmpipeUmbraCounts(benchmark::State& state) {
  peer::OsMesaPeer gl(kCountsSize, kCountsSize);
  const uint8_t black[4] = {0, 0, 0, 0};
  gl.clear(black, 1.0f, 0);
  for (const pipeline::ClipMesh* m : {&countsScene().bunny, &countsScene().ground})
    gl.draw(pipeline::depthPrepassState(false), m->clip, {}, m->indices);
  const pipeline::ClipMesh& quads = countsScene().shadow_quads;
  const std::vector<glm::vec4> colors(quads.clip.size(), countColor().color);
  auto drawSide = [&](int side) {
    gl.clearColor(glm::vec4(0.0f));
    gl.draw(sideState(side), quads.clip, colors, quads.indices);
  };
  for (auto _ : state) {
    drawSide(0);
    drawSide(1);
    gl.finish();
  }
  // Both targets, byte for byte. A few pixels differ by one face's count
  // (10 of 24,804 on the project's machine), all on the bunny, where a
  // volume side starts at the caster's surface and LESS compares two nearly
  // equal depths, which llvmpipe's depth interpolation (not bit for bit
  // penumbra's) may decide the other way; more than 0.1% fails.
  PenumbraCounts ours(1);
  ours.run();
  int64_t off = 0, written = 0;
  for (int side = 0; side < 2; ++side) {
    drawSide(side);
    const std::vector<uint8_t> theirs = gl.readColor();
    for (int y = 0; y < kCountsSize; ++y) {
      const uint8_t* row = ours.targets[side].row(y);
      const uint8_t* their_row = theirs.data() + static_cast<size_t>(y) * kCountsSize * 4;
      for (int x = 0; x < kCountsSize; ++x) {
        off += std::memcmp(row + 4 * x, their_row + 4 * x, 4) != 0;
        written += row[4 * x] != 0;
      }
    }
  }
  state.counters["pixels_written"] = static_cast<double>(written);
  state.counters["pixels_off"] = static_cast<double>(off);
  if (written == 0 || off * 1000 > written)
    state.SkipWithError("llvmpipe's counts are not penumbra's (pixels_off)");
  const raster::DrawCounters c = PenumbraCounts(1, true).run();
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(c.fragments_rasterized));
}

}  // namespace bench
