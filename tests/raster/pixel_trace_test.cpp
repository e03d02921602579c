// Pixel history: every fragment that reached the pixel, in order, with the
// test that rejected it or the target before and after blending, and the
// channels that saturated; and a traced device writes the same bytes.
#include <gtest/gtest.h>

#include "raster/device.hpp"
#include "raster/pixel_trace.hpp"
#include "shaders_cpp/basic.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using raster::FragmentFate;

// A window-space rectangle [x0, x1] x [y0, y1] at NDC depth z, as two triangles.
std::vector<glm::vec4> rect(float x0, float y0, float x1, float y1, float z, int w, int h) {
  auto c = [&](float x, float y) { return testing_support::windowToClip({x, y}, z, 1.0f, w, h); };
  return {c(x0, y0), c(x1, y0), c(x1, y1), c(x0, y0), c(x1, y1), c(x0, y1)};
}

struct Plus1 {  // adds 1 to an integer target
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<1>& o) const {
    o.icolor[0] = glm::ivec4(1, 0, 0, 0);
  }
};

struct Scene {
  explicit Scene(raster::PixelTrace* trace) : device({.threads = 2, .trace = trace}), t(64, 64) {}
  raster::Device device;
  testing_support::Target t;
};

// Two additive quads over (10, 10), then a depth-tested one behind them.
void drawBlendScene(Scene& s) {
  raster::PipelineState add;
  add.blend[0] = raster::BlendState::additive();
  const auto a = rect(0, 0, 32, 32, 0.0f, 64, 64);
  const auto b = rect(8, 8, 40, 40, 0.0f, 64, 64);
  s.device.draw(s.t.fb, add, std::span<const glm::vec4>(a), shaders::ClipPositionVertex{},
                shaders::ConstantColor{{0.5f, 0.25f, 0.0f, 1.0f}});
  s.device.draw(s.t.fb, add, std::span<const glm::vec4>(b), shaders::ClipPositionVertex{},
                shaders::ConstantColor{{0.75f, 0.25f, 0.0f, 1.0f}});
  raster::PipelineState depth;
  depth.depth_stencil.depth_test = true;
  depth.depth_stencil.depth_write = true;
  // Covers (10, 10) but not its whole 8x8 block, so hi-z keeps the block.
  const auto front = rect(4, 4, 11, 11, -0.5f, 64, 64);
  s.device.draw(s.t.fb, depth, std::span<const glm::vec4>(front), shaders::ClipPositionVertex{},
                shaders::ConstantColor{{0.0f, 0.0f, 1.0f, 1.0f}});
  const auto behind = rect(4, 4, 11, 11, 0.5f, 64, 64);
  s.device.draw(s.t.fb, depth, std::span<const glm::vec4>(behind), shaders::ClipPositionVertex{},
                shaders::ConstantColor{{1.0f, 1.0f, 1.0f, 1.0f}});
}

TEST(PixelTrace, ShowsBothBlendedFragmentsInOrderWithBeforeAndAfter) {
  raster::PixelTrace trace(10, 10);
  trace.setPass("blend");
  Scene s(&trace);
  drawBlendScene(s);
  const auto& f = trace.fragments();
  ASSERT_EQ(f.size(), 4u) << trace.table();
  EXPECT_EQ(f[0].draw, 0);
  EXPECT_EQ(f[1].draw, 1);
  EXPECT_EQ(f[0].pass, "blend");
  EXPECT_EQ(f[0].fate, FragmentFate::Written);
  ASSERT_EQ(f[0].targets.size(), 1u);
  // 0.5 -> round(127.5) = 128 (nearest even at .5 is 128); 0.25 -> 64 (63.75).
  EXPECT_EQ(f[0].targets[0].before, glm::vec4(0.0f));
  EXPECT_EQ(f[0].targets[0].after, glm::vec4(128 / 255.0f, 64 / 255.0f, 0.0f, 1.0f));
  EXPECT_EQ(f[0].targets[0].flags, (std::array<char, 4>{' ', ' ', ' ', ' '}));
  // Second: starts where the first ended; 128/255 + 0.75 > 1 saturates red,
  // alpha 1 + 1 saturates too.
  EXPECT_EQ(f[1].targets[0].before, f[0].targets[0].after);
  EXPECT_EQ(f[1].targets[0].after, glm::vec4(1.0f, 128 / 255.0f, 0.0f, 1.0f));
  EXPECT_EQ(f[1].targets[0].flags, (std::array<char, 4>{'s', ' ', ' ', 's'}));
  EXPECT_EQ(f[1].color[0], glm::vec4(0.75f, 0.25f, 0.0f, 1.0f));
  // Third writes depth; the fourth, behind it, fails the early depth test.
  EXPECT_EQ(f[2].fate, FragmentFate::Written);
  EXPECT_EQ(f[2].depth_before, 0xffffffu);
  EXPECT_LT(f[2].depth_after, f[2].depth_before);
  EXPECT_EQ(f[3].fate, FragmentFate::EarlyDepth);
  EXPECT_EQ(f[3].depth_before, f[2].depth_after);
  EXPECT_FALSE(f[3].shaded);
  const std::string table = trace.table();
  EXPECT_NE(table.find("pixel (10, 10): 4 fragments"), std::string::npos) << table;
  EXPECT_NE(table.find("r saturated"), std::string::npos) << table;
  EXPECT_NE(table.find("early-depth"), std::string::npos) << table;
}

TEST(PixelTrace, ATracedDeviceWritesTheSameBytes) {
  raster::PixelTrace trace(10, 10);
  Scene traced(&trace), plain(nullptr);
  drawBlendScene(traced);
  drawBlendScene(plain);
  EXPECT_TRUE(std::ranges::equal(traced.t.color.bytes(), plain.t.color.bytes()));
  EXPECT_TRUE(std::ranges::equal(traced.t.ds.depthKeys(), plain.t.ds.depthKeys()));
}

TEST(PixelTrace, HiZScissorAndStencilRejectionsAreNamed) {
  raster::PixelTrace trace(12, 12);
  Scene s(&trace);
  raster::PipelineState depth;
  depth.depth_stencil.depth_test = true;
  depth.depth_stencil.depth_write = true;
  const auto near = rect(0, 0, 64, 64, -0.5f, 64, 64);
  const auto far = rect(0, 0, 64, 64, 0.5f, 64, 64);
  s.device.draw(s.t.fb, depth, std::span<const glm::vec4>(near), shaders::ClipPositionVertex{},
                raster::NullFragment{});
  // Whole block behind: rejected by hierarchical depth before any sample.
  s.device.draw(s.t.fb, depth, std::span<const glm::vec4>(far), shaders::ClipPositionVertex{},
                raster::NullFragment{});
  raster::PipelineState scissored;
  scissored.rasterizer.scissor_enable = true;
  scissored.rasterizer.scissor = {0, 0, 8, 8};
  s.device.draw(s.t.fb, scissored, std::span<const glm::vec4>(near), shaders::ClipPositionVertex{},
                shaders::ConstantColor{});
  raster::PipelineState stencil;
  stencil.depth_stencil.stencil_test = true;
  stencil.depth_stencil.front.func = raster::CompareFunc::Equal;
  stencil.depth_stencil.front.ref = 1;
  stencil.depth_stencil.back = stencil.depth_stencil.front;
  s.device.draw(s.t.fb, stencil, std::span<const glm::vec4>(near), shaders::ClipPositionVertex{},
                shaders::ConstantColor{});
  const auto& f = trace.fragments();
  ASSERT_EQ(f.size(), 4u) << trace.table();
  EXPECT_EQ(f[0].fate, FragmentFate::Written);
  EXPECT_EQ(f[1].fate, FragmentFate::HiZ);
  EXPECT_EQ(f[2].fate, FragmentFate::Scissor);
  EXPECT_EQ(f[3].fate, FragmentFate::EarlyStencil);
}

TEST(PixelTrace, IntegerTargetsReportWrapAndSaturation) {
  for (auto policy : {raster::IntegerOverflow::Wrap, raster::IntegerOverflow::Saturate}) {
    raster::PixelTrace trace(1, 1);
    raster::PrecisionModel model;
    model.integer_overflow = policy;
    raster::Device d({.threads = 1, .precision = model, .trace = &trace});
    raster::ColorSurface c(4, 4, raster::ColorFormat::R16_SINT);
    c.clearInteger(32767);
    raster::Framebuffer fb;
    fb.color[0] = &c;
    raster::PipelineState add;
    add.blend[0] = raster::BlendState::additive();
    const auto q = rect(0, 0, 4, 4, 0.0f, 4, 4);
    d.draw(fb, add, std::span<const glm::vec4>(q), shaders::ClipPositionVertex{}, Plus1{});
    ASSERT_EQ(trace.fragments().size(), 1u);
    const raster::TracedTarget& t = trace.fragments()[0].targets.at(0);
    EXPECT_EQ(t.before.r, 32767.0f);
    EXPECT_EQ(t.flags[0], policy == raster::IntegerOverflow::Wrap ? 'w' : 's');
    EXPECT_EQ(t.after.r, policy == raster::IntegerOverflow::Wrap ? -32768.0f : 32767.0f);
    // The table prints the integer the program wrote, not its zero float view.
    const std::string table = trace.table();
    EXPECT_NE(table.find("out0=(1, 0, 0, 0)"), std::string::npos) << table;
    EXPECT_NE(table.find("target0 R16_SINT (32767) -> ("), std::string::npos) << table;
  }
}

// An RGBA8 sum that reaches 255 exactly loses nothing: no flag; one more
// code saturates.
TEST(PixelTrace, Unorm8SaturationIsFlaggedOnlyPast255) {
  for (int start : {240, 241}) {
    raster::PixelTrace trace(1, 1);
    raster::Device d({.threads = 1, .trace = &trace});
    raster::ColorSurface c(4, 4, raster::ColorFormat::RGBA8_UNORM);
    c.clear({static_cast<uint8_t>(start), 0, 0, 0});
    raster::Framebuffer fb;
    fb.color[0] = &c;
    raster::PipelineState add;
    add.blend[0] = raster::BlendState::additive();
    const auto q = rect(0, 0, 4, 4, 0.0f, 4, 4);
    d.draw(fb, add, std::span<const glm::vec4>(q), shaders::ClipPositionVertex{},
           shaders::ConstantColor{glm::vec4(15.0f / 255.0f, 0.0f, 0.0f, 0.0f)});
    ASSERT_EQ(trace.fragments().size(), 1u);
    const raster::TracedTarget& t = trace.fragments()[0].targets.at(0);
    EXPECT_EQ(c.row(1)[4], 255);
    EXPECT_EQ(t.flags[0], start == 240 ? ' ' : 's') << start;
    // 8-bit targets print as their bytes (a carry-packed study reads bytes);
    // a long pass name is printed whole.
    const std::string table = trace.table();
    EXPECT_NE(table.find("RGBA8_UNORM bytes (" + std::to_string(start) +
                         ", 0, 0, 0) -> bytes (255, "
                         "0, 0, 0)"),
              std::string::npos)
        << table;
  }
  raster::PixelTrace trace(0, 0);
  trace.setPass("hard shadow volumes (the umbra), light 2 of 3");
  raster::Device d({.threads = 1, .trace = &trace});
  raster::ColorSurface c(4, 4, raster::ColorFormat::RGBA8_UNORM);
  raster::Framebuffer fb;
  fb.color[0] = &c;
  const auto q = rect(0, 0, 4, 4, 0.0f, 4, 4);
  d.draw(fb, raster::PipelineState{}, std::span<const glm::vec4>(q), shaders::ClipPositionVertex{},
         shaders::ConstantColor{glm::vec4(7.0f / 255.0f, 0.0f, 0.0f, 0.0f)});
  const std::string table = trace.table();
  EXPECT_NE(table.find("hard shadow volumes (the umbra), light 2 of 3"), std::string::npos)
      << table;
  EXPECT_NE(table.find("bytes (0, 0, 0, 0) -> bytes (7, 0, 0, 0)"), std::string::npos) << table;
}

}  // namespace

// A batched draw keeps the object named when it was recorded, not the one
// named when the batch runs; the trace's light is the one set for the pass.
TEST(PixelTrace, RowsNameTheDrawsObjectAndThePassLight) {
  raster::PixelTrace trace(10, 10);
  Scene s(&trace);
  trace.setPass("counting");
  trace.setLight(1);
  raster::PipelineState add;
  add.blend[0] = raster::BlendState::additive();
  const auto a = rect(0, 0, 32, 32, 0.0f, 64, 64);
  {
    raster::BatchScope batch(s.device);
    s.device.labelDraws("veil");
    s.device.draw(s.t.fb, add, std::span<const glm::vec4>(a), shaders::ClipPositionVertex{},
                  shaders::ConstantColor{{0.25f, 0.0f, 0.0f, 1.0f}});
    s.device.labelDraws("");
    s.device.draw(s.t.fb, add, std::span<const glm::vec4>(a), shaders::ClipPositionVertex{},
                  shaders::ConstantColor{{0.25f, 0.0f, 0.0f, 1.0f}});
    batch.submit();
  }
  ASSERT_EQ(trace.fragments().size(), 2u);
  EXPECT_EQ(trace.fragments()[0].object, "veil");
  EXPECT_EQ(trace.fragments()[1].object, "");
  EXPECT_EQ(trace.fragments()[0].light, 1);
  const std::string table = trace.table();
  EXPECT_NE(table.find("counting                     1  veil"), std::string::npos) << table;
  EXPECT_NE(table.find("counting                     1  -"), std::string::npos) << table;
}
