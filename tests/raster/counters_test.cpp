// Per-draw counters: partition identities, what each rejection stage counts,
// and that counting off yields zeros and the same pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "shaders_cpp/basic.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using testing_support::Target;

void expectPartitions(const raster::DrawCounters& c) {
  EXPECT_EQ(c.fragments_rasterized,
            c.fragments_scissor + c.fragments_hiz + c.fragments_depth_bounds +
                c.fragments_early_stencil + c.fragments_early_depth + c.fragments_late_stencil +
                c.fragments_late_depth + c.fragments_discarded + c.fragments_written);
  EXPECT_EQ(c.fragments_shaded, c.fragments_discarded + c.fragments_late_stencil +
                                    c.fragments_late_depth + c.fragments_written);
}

std::vector<glm::vec4> quad(float x0, float y0, float x1, float y1, float z) {
  return {{x0, y0, z, 1}, {x1, y0, z, 1}, {x1, y1, z, 1},
          {x0, y0, z, 1}, {x1, y1, z, 1}, {x0, y1, z, 1}};
}

raster::DrawCounters draw(raster::Device& d, Target& t, const raster::PipelineState& s,
                          const std::vector<glm::vec4>& v) {
  return d.draw(t.fb, s, std::span<const glm::vec4>(v), shaders::ClipPositionVertex{},
                raster::NullFragment{});
}

TEST(Counters, FullScreenQuadCountsEveryPixelOnce) {
  Target t(64, 64);
  raster::Device d({.threads = 2, .tile_size = 16, .counters = true});
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = true;
  const raster::DrawCounters c = draw(d, t, s, quad(-1, -1, 1, 1, 0));
  EXPECT_EQ(c.triangles_in, 2u);
  EXPECT_EQ(c.triangles_setup, 2u);
  EXPECT_EQ(c.fragments_rasterized, 64u * 64u);
  EXPECT_EQ(c.fragments_written, 64u * 64u);
  EXPECT_EQ(c.tiles_touched, 16u);
  EXPECT_EQ(c.blocks_touched, 64u + 8u);  // the diagonal's 8 blocks are touched by both triangles
  expectPartitions(c);
}

TEST(Counters, HierarchicalDepthRejectsOccludedBlocksWhole) {
  Target t(64, 64);
  raster::Device d({.threads = 1, .counters = true});
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = true;
  draw(d, t, s, quad(-1, -1, 1, 1, -0.5f));  // near occluder everywhere
  const raster::DrawCounters c = draw(d, t, s, quad(-1, -1, 1, 1, 0.5f));  // behind it
  EXPECT_EQ(c.fragments_hiz, 64u * 64u);
  EXPECT_EQ(c.blocks_hiz_rejected, 64u + 8u);
  EXPECT_EQ(c.fragments_shaded, 0u);
  expectPartitions(c);
}

TEST(Counters, HierarchicalDepthStaysOffWhenDepthFailChangesStencil) {
  Target t(64, 64);
  raster::Device d({.threads = 1, .counters = true});
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = true;
  draw(d, t, s, quad(-1, -1, 1, 1, -0.5f));
  raster::PipelineState zfail = s;
  zfail.depth_stencil.depth_write = false;
  zfail.depth_stencil.stencil_test = true;
  zfail.depth_stencil.front.depth_fail =
      raster::StencilOp::IncrWrap;  // z-fail volumes need every fragment
  const raster::DrawCounters c = draw(d, t, zfail, quad(-1, -1, 1, 1, 0.5f));
  EXPECT_EQ(c.fragments_hiz, 0u);
  EXPECT_EQ(c.fragments_early_depth, 64u * 64u);
  EXPECT_EQ(t.ds.stencilAt(10, 10), 1);
  expectPartitions(c);
}

// A colour draw whose tests write nothing (stencil NOTEQUAL 0 with Keep ops,
// depth LESS without writes) runs a block's tests at once where the block
// lies inside the surface (DrawContext::quiet_tests) and sample by sample at
// a ragged edge (60 = 7.5 blocks): stencil failures counted apart from depth
// failures, and the colour written exactly where both pass.
TEST(Counters, QuietTestsCountStencilAndDepthFailuresApart) {
  for (const int size : {64, 60}) {
    Target t(size, size);
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        t.ds.stencilRow(y)[x] = x < 32 ? 1 : 0;
        if (y < 16) t.ds.depthRow(y)[x] = 0;  // nearer than the quad
      }
    }
    raster::Device d({.threads = 2, .tile_size = 16, .counters = true});
    raster::PipelineState s;
    s.depth_stencil.depth_test = true;
    s.depth_stencil.depth_write = false;
    s.depth_stencil.hierarchical_depth = false;  // the summaries were not refreshed above
    s.depth_stencil.stencil_test = true;
    s.depth_stencil.front.func = s.depth_stencil.back.func = raster::CompareFunc::NotEqual;
    const std::vector<glm::vec4> v = quad(-1, -1, 1, 1, 0);
    const raster::DrawCounters c =
        d.draw(t.fb, s, std::span<const glm::vec4>(v), shaders::ClipPositionVertex{},
               shaders::ConstantColor{glm::vec4(1.0f)});
    const uint64_t n = static_cast<uint64_t>(size);
    EXPECT_EQ(c.fragments_rasterized, n * n) << size;
    EXPECT_EQ(c.fragments_early_stencil, (n - 32) * n) << size;
    EXPECT_EQ(c.fragments_early_depth, 32u * 16u) << size;
    EXPECT_EQ(c.fragments_shaded, 32u * (n - 16)) << size;
    EXPECT_EQ(c.fragments_written, 32u * (n - 16)) << size;
    expectPartitions(c);
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x)
        ASSERT_EQ(t.color.row(y)[4 * x], x < 32 && y >= 16 ? 255 : 0)
            << size << " " << x << "," << y;
    }
  }
}

TEST(Counters, ScissorStencilCullDegenerateAndNonFinite) {
  Target t(64, 64);
  raster::Device d({.threads = 1, .counters = true});
  raster::PipelineState s = testing_support::coverageCountState();
  s.rasterizer.scissor_enable = true;
  s.rasterizer.scissor = {0, 0, 16, 64};  // keep the left quarter
  raster::DrawCounters c = draw(d, t, s, quad(-1, -1, 1, 1, 0));
  EXPECT_EQ(c.fragments_scissor, 48u * 64u);
  EXPECT_EQ(c.fragments_written, 16u * 64u);
  expectPartitions(c);

  raster::PipelineState st = s;
  st.rasterizer.scissor_enable = false;
  st.depth_stencil.front.func = st.depth_stencil.back.func = raster::CompareFunc::Equal;  // ref 0
  c = draw(d, t, st, quad(-1, -1, 1, 1, 0));
  EXPECT_EQ(c.fragments_early_stencil, 16u * 64u);
  expectPartitions(c);

  raster::PipelineState cull;
  cull.rasterizer.cull = raster::CullMode::Back;
  std::vector<glm::vec4> v = quad(-1, -1, 1, 1, 0);
  std::swap(v[1], v[2]);  // first triangle now clockwise: back-facing
  v.push_back({0, 0, 0, 1});
  v.push_back({0, 0, 0, 1});
  v.push_back({0.5f, 0.5f, 0, 1});  // degenerate
  v.push_back({NAN, 0, 0, 1});
  v.push_back({0, 1, 0, 1});
  v.push_back({1, 0, 0, 1});  // non-finite
  v.push_back({2, 2, 0, 1});
  v.push_back({3, 2, 0, 1});
  v.push_back({2, 3, 0, 1});  // inside the guard band, outside the render area
  c = draw(d, t, cull, v);
  EXPECT_EQ(c.triangles_in, 5u);
  EXPECT_EQ(c.triangles_culled, 1u);
  EXPECT_EQ(c.triangles_degenerate, 1u);
  EXPECT_EQ(c.triangles_nonfinite, 1u);
  EXPECT_EQ(c.triangles_outside, 1u);
  EXPECT_EQ(c.triangles_setup, 1u);
}

TEST(Counters, OffYieldsZerosAndTheSamePixels) {
  Target a(64, 64), b(64, 64);
  raster::Device on({.threads = 1, .counters = true}), off({.threads = 1});
  const raster::PipelineState s = testing_support::coverageCountState();
  const auto v = quad(-0.7f, -0.9f, 0.6f, 0.8f, 0);
  EXPECT_NE(draw(on, a, s, v), raster::DrawCounters{});
  EXPECT_EQ(draw(off, b, s, v), raster::DrawCounters{});
  EXPECT_TRUE(std::equal(a.ds.stencil().begin(), a.ds.stencil().end(), b.ds.stencil().begin()));
}

}  // namespace
