// The exactness contract's rule 5: the same draws give byte-identical buffers
// and identical counters for 1, 2 and 7 threads and tile sizes 8, 64 and 256.
#include <gtest/gtest.h>

#include "pipeline/bunny_plane.hpp"
#include "tests/support/render_helpers.hpp"

namespace {

struct Result {
  std::vector<uint8_t> color;
  std::vector<uint32_t> depth;
  std::vector<uint8_t> stencil;
  raster::DrawCounters counters;
};

Result renderBunny(const pipeline::BunnyPlaneScene& scene, int threads, int tile,
                   raster::DepthFormat format) {
  testing_support::Target t(scene.width, scene.height, format);
  raster::Device d({.threads = threads, .tile_size = tile, .counters = true});
  const raster::PipelineState a = pipeline::depthPrepassState(true);
  const raster::PipelineState b = pipeline::zpassShadowVolumeState(true);
  Result r;
  for (const pipeline::ClipMesh* m : {&scene.bunny, &scene.ground}) {
    std::vector<shaders::ColoredVertex> v;
    for (size_t i = 0; i < m->clip.size(); ++i)
      v.push_back({m->clip[i], m->color[i]});
    r.counters += d.draw(t.fb, a, std::span<const shaders::ColoredVertex>(v),
                         std::span<const uint32_t>(m->indices), shaders::ColoredVertexProgram{},
                         shaders::InterpolatedColor{});
  }
  r.counters +=
      testing_support::drawClip(d, t, b, scene.shadow_quads.clip, scene.shadow_quads.indices);
  r.counters.tiles_touched = 0;  // the one counter that depends on the tile size
  r.color.assign(t.color.bytes().begin(), t.color.bytes().end());
  r.depth.assign(t.ds.depthKeys().begin(), t.ds.depthKeys().end());
  r.stencil.assign(t.ds.stencil().begin(), t.ds.stencil().end());
  return r;
}

TEST(Determinism, BuffersIdenticalForAnyThreadCountAndTileSize) {
  const pipeline::BunnyPlaneScene scene = pipeline::makeBunnyPlane(256, 256);
  for (raster::DepthFormat format :
       {raster::DepthFormat::D24_UNORM_S8_UINT, raster::DepthFormat::D32_FLOAT_S8_UINT}) {
    const Result ref = renderBunny(scene, 1, 64, format);
    for (int threads : {1, 2, 7}) {
      for (int tile : {8, 64, 256}) {
        const Result r = renderBunny(scene, threads, tile, format);
        EXPECT_EQ(r.color, ref.color) << threads << " threads, tile " << tile;
        EXPECT_EQ(r.depth, ref.depth) << threads << " threads, tile " << tile;
        EXPECT_EQ(r.stencil, ref.stencil) << threads << " threads, tile " << tile;
        EXPECT_EQ(r.counters, ref.counters) << threads << " threads, tile " << tile;
      }
    }
  }
}

TEST(Determinism, RandomTrianglesIdenticalAcrossTileSizes) {
  for (auto kind : {testing_support::TriangleKind::General, testing_support::TriangleKind::Huge}) {
    const auto set = testing_support::randomTriangles(kind, 11, 200, 136, 300);
    std::vector<uint8_t> ref;
    for (int tile : {8, 16, 32, 128, 256}) {
      for (int threads : {1, 2, 7}) {
        testing_support::Target t(200, 136);
        raster::Device d({.threads = threads, .tile_size = tile});
        raster::PipelineState s = testing_support::coverageCountState();
        s.depth_stencil.depth_test = true;
        s.depth_stencil.depth_write = true;
        testing_support::drawClip(d, t, s, set.clip, set.indices);
        std::vector<uint8_t> got(t.ds.stencil().begin(), t.ds.stencil().end());
        for (uint32_t k : t.ds.depthKeys())
          got.push_back(static_cast<uint8_t>(k ^ (k >> 8) ^ (k >> 16)));
        if (ref.empty()) ref = got;
        EXPECT_EQ(got, ref) << "tile " << tile << " threads " << threads;
      }
    }
  }
}

}  // namespace
