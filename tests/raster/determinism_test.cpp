// The exactness contract's rule 5: the same draws give byte-identical buffers
// and identical counters for 1, 2 and 7 threads and tile sizes 8, 64 and 256.
#include <gtest/gtest.h>

#include <stdexcept>
#include <utility>

#include "pipeline/scene/bunny_plane.hpp"
#include "raster/texture.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

struct Result {
  std::vector<uint8_t> color;
  std::vector<uint32_t> depth;
  std::vector<uint8_t> stencil;
  raster::DrawCounters counters;
};

Result renderBunny(const pipeline::BunnyPlaneScene& scene, int threads, int tile,
                   raster::DepthFormat format, bool hiz = true) {
  testing_support::Target t(scene.width, scene.height, format);
  raster::Device d({.threads = threads, .tile_size = tile, .counters = true});
  raster::PipelineState a = pipeline::depthPrepassState(true);
  raster::PipelineState b = pipeline::zpassShadowVolumeState(true);
  a.depth_stencil.hierarchical_depth = b.depth_stencil.hierarchical_depth = hiz;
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

TEST(Determinism, HierarchicalDepthChangesNoByte) {
  const pipeline::BunnyPlaneScene scene = pipeline::makeBunnyPlane(256, 256);
  const Result on = renderBunny(scene, 2, 64, raster::DepthFormat::D24_UNORM_S8_UINT, true);
  const Result off = renderBunny(scene, 2, 64, raster::DepthFormat::D24_UNORM_S8_UINT, false);
  EXPECT_EQ(on.color, off.color);
  EXPECT_EQ(on.depth, off.depth);
  EXPECT_EQ(on.stencil, off.stencil);
  // What it saves: the volumes' blocks behind the prepass depth.
  EXPECT_GT(on.counters.fragments_hiz, 50000u);  // 82,224 when written
  EXPECT_EQ(off.counters.fragments_hiz, 0u);
  EXPECT_EQ(off.counters.fragments_early_depth,
            on.counters.fragments_early_depth + on.counters.fragments_hiz);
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

namespace {

// Deferred execution must not change a byte: the bunny_plane passes and a
// stack of blended quads, drawn one by one and as one batch, whose recorded
// draws run at the submit only or every 7 draws (their buffers then reused).
TEST(Determinism, BatchEqualsImmediateDraws) {
  const pipeline::BunnyPlaneScene scene = pipeline::makeBunnyPlane(256, 256);
  for (const auto& [threads, run_draws] : {std::pair{1, 4096}, {2, 4096}, {1, 7}, {2, 7}}) {
    testing_support::Target a(256, 256), b(256, 256);
    raster::Device immediate({.threads = threads, .counters = true}),
        batched({.threads = threads, .counters = true, .batch_run_draws = run_draws});
    raster::DrawCounters ci, cb;
    int draws = 0;
    auto passes = [&](raster::Device& d, testing_support::Target& t, raster::DrawCounters& total) {
      draws = 0;
      for (const pipeline::ClipMesh* m : {&scene.bunny, &scene.ground}) {
        std::vector<shaders::ColoredVertex> v;
        for (size_t i = 0; i < m->clip.size(); ++i)
          v.push_back({m->clip[i], m->color[i]});
        total += d.draw(t.fb, pipeline::depthPrepassState(true),
                        std::span<const shaders::ColoredVertex>(v),
                        std::span<const uint32_t>(m->indices), shaders::ColoredVertexProgram{},
                        shaders::InterpolatedColor{});
        ++draws;
      }
      total += testing_support::drawClip(d, t, pipeline::zpassShadowVolumeState(false),
                                         scene.shadow_quads.clip, scene.shadow_quads.indices);
      ++draws;
      raster::PipelineState over;
      over.blend[0] = {true,
                       raster::BlendOp::Add,
                       raster::BlendOp::Add,
                       raster::BlendFactor::SrcAlpha,
                       raster::BlendFactor::OneMinusSrcAlpha,
                       raster::BlendFactor::One,
                       raster::BlendFactor::Zero};
      const auto set =
          testing_support::randomTriangles(testing_support::TriangleKind::General, 5, 256, 256, 60);
      std::vector<shaders::ColoredVertex> v;
      for (size_t i = 0; i < set.clip.size(); ++i) {
        v.push_back({set.clip[i], glm::vec4(static_cast<float>(i % 7) / 7.0f, 0.3f, 0.9f, 0.4f)});
      }
      for (size_t i = 0; i + 2 < set.indices.size(); i += 3) {
        total += d.draw(t.fb, over, std::span<const shaders::ColoredVertex>(v),
                        std::span<const uint32_t>(set.indices).subspan(i, 3),
                        shaders::ColoredVertexProgram{}, shaders::InterpolatedColor{});
        ++draws;
      }
    };
    passes(immediate, a, ci);
    batched.beginBatch();
    raster::DrawCounters recorded;  // draw() reports the primitive stage; submitBatch() the totals
    passes(batched, b, recorded);
    cb = batched.submitBatch();
    EXPECT_EQ(batched.batchRuns(), run_draws == 7 ? static_cast<uint64_t>((draws + 6) / 7) : 1u)
        << draws << " draws";
    EXPECT_TRUE(
        std::equal(a.color.bytes().begin(), a.color.bytes().end(), b.color.bytes().begin()));
    EXPECT_TRUE(
        std::equal(a.ds.depthKeys().begin(), a.ds.depthKeys().end(), b.ds.depthKeys().begin()));
    EXPECT_TRUE(std::equal(a.ds.stencil().begin(), a.ds.stencil().end(), b.ds.stencil().begin()));
    // Per draw vs per batch: the batch's tiles are those of all its runs.
    EXPECT_EQ(cb.tiles_touched, 16u);
    ci.tiles_touched = cb.tiles_touched = 0;
    EXPECT_EQ(ci, cb);
  }
}

struct SampleFirst {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* source = nullptr;
  auto sampledTextures() const { return std::array{source}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    out.color[0] = source->fetch(in.x, in.y);
  }
};

TEST(Determinism, BatchRefusesDependenciesBetweenItsDraws) {
  const std::vector<glm::vec4> quad = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1}};
  raster::ColorSurface a(32, 32), b(32, 32), small(16, 16);
  raster::Framebuffer to_a, to_b, to_small;
  to_a.color[0] = &a;
  to_b.color[0] = &b;
  to_small.color[0] = &small;
  const raster::Texture tex_a = raster::Texture::tex2D(a);
  raster::Device d({.threads = 1});
  d.beginBatch();
  d.draw(to_a, raster::PipelineState{}, std::span<const glm::vec4>(quad),
         shaders::ClipPositionVertex{}, shaders::ConstantColor{});
  // Sampling what an earlier draw of the batch renders: refused.
  EXPECT_THROW(d.draw(to_b, raster::PipelineState{}, std::span<const glm::vec4>(quad),
                      shaders::ClipPositionVertex{}, SampleFirst{&tex_a}),
               raster::InvalidArgument);
  // Another size in one batch: refused.
  EXPECT_THROW(d.draw(to_small, raster::PipelineState{}, std::span<const glm::vec4>(quad),
                      shaders::ClipPositionVertex{}, shaders::ConstantColor{}),
               raster::InvalidArgument);
  d.submitBatch();
  // After the submit the same sampling draw is fine.
  d.draw(to_b, raster::PipelineState{}, std::span<const glm::vec4>(quad),
         shaders::ClipPositionVertex{}, SampleFirst{&tex_a});
  EXPECT_EQ(b.row(31)[0], 255);
  EXPECT_THROW(d.submitBatch(), raster::InvalidArgument);
  // Rendering into what an earlier draw of the batch samples: refused, also
  // after many draws into the same target with the same texture (the batch
  // keeps each surface and texture once).
  d.beginBatch();
  for (int i = 0; i < 100; ++i)
    d.draw(to_b, raster::PipelineState{}, std::span<const glm::vec4>(quad),
           shaders::ClipPositionVertex{}, SampleFirst{&tex_a});
  EXPECT_THROW(d.draw(to_a, raster::PipelineState{}, std::span<const glm::vec4>(quad),
                      shaders::ClipPositionVertex{}, shaders::ConstantColor{}),
               raster::InvalidArgument);
  d.submitBatch();
}

// A batch left by an exception is discarded: nothing it recorded runs, and
// the device takes a new batch (beginBatch would refuse a second open one).
TEST(Determinism, BatchScopeDiscardsAnUnsubmittedBatch) {
  const std::vector<glm::vec4> quad = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1}};
  raster::ColorSurface a(16, 16);
  a.clearColor(glm::vec4(0.0f));
  raster::Framebuffer to_a;
  to_a.color[0] = &a;
  raster::Device d({.threads = 1, .counters = true});
  try {
    raster::BatchScope batch(d);
    d.draw(to_a, raster::PipelineState{}, std::span<const glm::vec4>(quad),
           shaders::ClipPositionVertex{}, shaders::ConstantColor{glm::vec4(1.0f)});
    throw std::runtime_error("a pass failed half way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(a.row(15)[0], 0);                              // the recorded draw never ran
  EXPECT_THROW(d.submitBatch(), raster::InvalidArgument);  // no batch is open
  {
    raster::BatchScope batch(d);  // beginBatch accepts a new one
    d.draw(to_a, raster::PipelineState{}, std::span<const glm::vec4>(quad),
           shaders::ClipPositionVertex{}, shaders::ConstantColor{glm::vec4(1.0f)});
    EXPECT_EQ(a.row(15)[0], 0);  // deferred until submit
    const raster::DrawCounters c = batch.submit();
    EXPECT_EQ(a.row(15)[0], 255);
    EXPECT_GT(c.fragments_written, 0u);
  }
  EXPECT_THROW(d.submitBatch(), raster::InvalidArgument);  // submit closed it
}

// A batch whose draws run one at a time (batch_run_draws = 1) counts what one
// run of all of them counts: each tile once however many runs touched it,
// here tile 0 by the first two draws and the opposite corner's tile by the
// third, each a right triangle of 6.4 x 6.4 pixels inside its tile.
TEST(Determinism, EarlyRunsOfABatchCountEachTileOnce) {
  const std::vector<glm::vec4> corner = {{-1, -1, 0, 1}, {-0.9f, -1, 0, 1}, {-1, -0.9f, 0, 1}};
  const std::vector<glm::vec4> opposite = {{1, 1, 0, 1}, {0.9f, 1, 0, 1}, {1, 0.9f, 0, 1}};
  raster::DrawCounters totals[2];
  uint64_t runs[2] = {};
  for (const int run_draws : {1, 4096}) {
    raster::ColorSurface a(128, 128);
    raster::Framebuffer to_a;
    to_a.color[0] = &a;
    raster::Device d({.threads = 1, .counters = true, .batch_run_draws = run_draws});
    raster::BatchScope batch(d);
    for (const std::vector<glm::vec4>* tri : {&corner, &corner, &opposite}) {
      d.draw(to_a, raster::PipelineState{}, std::span<const glm::vec4>(*tri),
             shaders::ClipPositionVertex{}, shaders::ConstantColor{glm::vec4(1.0f)});
    }
    totals[run_draws == 1 ? 0 : 1] = batch.submit();
    runs[run_draws == 1 ? 0 : 1] = d.batchRuns();
  }
  EXPECT_EQ(runs[0], 3u);
  EXPECT_EQ(runs[1], 1u);
  EXPECT_EQ(totals[0].tiles_touched, 2u);
  EXPECT_EQ(totals[0], totals[1]);
  EXPECT_EQ(totals[0].triangles_in, 3u);
  EXPECT_THROW(raster::Device({.batch_run_draws = 0}), raster::InvalidArgument);
}

}  // namespace
