// Bad input is refused at the call that received it, with a message that says
// what and where; NaN vertices drop their triangle and are counted.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/raster_draw_helpers.hpp"

namespace {

using testing_support::Target;

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const raster::InvalidArgument& e) {
    return e.what();
  }
  return "";
}

const std::vector<glm::vec4> kTri = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {0, 1, 0, 1}};

TEST(BadInput, SurfaceSizes) {
  EXPECT_NE(errorOf([] { raster::ColorSurface(0, 16); }).find("outside 1..8192"),
            std::string::npos);
  EXPECT_NE(errorOf([] { raster::ColorSurface(16, 8193); }), "");
  EXPECT_NE(
      errorOf([] { raster::DepthStencilSurface(-1, 4, raster::DepthFormat::D24_UNORM_S8_UINT); }),
      "");
  EXPECT_NE(errorOf([] { raster::DepthStencilSurface(4, 4, static_cast<raster::DepthFormat>(9)); }),
            "");
}

TEST(BadInput, DeviceConfig) {
  EXPECT_NE(errorOf([] { raster::Device({.tile_size = 48}); }).find("tile_size 48"),
            std::string::npos);
  EXPECT_NE(errorOf([] { raster::Device({.tile_size = 512}); }), "");
  EXPECT_NE(errorOf([] { raster::Device({.threads = -1}); }), "");
}

TEST(BadInput, UnknownEnumsAndRanges) {
  Target t(16, 16);
  raster::Device d({.threads = 1});
  auto drawWith = [&](raster::PipelineState s) {
    return errorOf([&] {
      testing_support::drawClip(d, t, s, kTri, std::vector<uint32_t>{0, 1, 2});
    });
  };
  raster::PipelineState s;
  s.depth_stencil.depth_func = static_cast<raster::CompareFunc>(8);
  EXPECT_NE(drawWith(s).find("depth_stencil.depth_func"), std::string::npos);
  s = raster::PipelineState{};
  s.depth_stencil.back.pass = static_cast<raster::StencilOp>(200);
  EXPECT_NE(drawWith(s).find("depth_stencil.back.pass"), std::string::npos);
  s = raster::PipelineState{};
  s.rasterizer.cull = static_cast<raster::CullMode>(3);
  EXPECT_NE(drawWith(s).find("rasterizer.cull"), std::string::npos);
  s = raster::PipelineState{};
  s.viewport.max_depth = 2.0f;
  EXPECT_NE(drawWith(s).find("viewport.depth"), std::string::npos);
  s = raster::PipelineState{};
  s.rasterizer.slope_scaled_depth_bias = INFINITY;
  EXPECT_NE(drawWith(s), "");
  s = raster::PipelineState{};
  s.color_write_mask[2] = 0x1f;
  EXPECT_NE(drawWith(s).find("color_write_mask"), std::string::npos);
}

TEST(BadInput, IndicesAndTargets) {
  Target t(16, 16);
  raster::Device d({.threads = 1});
  const raster::PipelineState s;
  EXPECT_NE(errorOf([&] {
              testing_support::drawClip(d, t, s, kTri, std::vector<uint32_t>{0, 1, 3});
            }).find("index 2 = 3 is out of range (3 vertices)"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              testing_support::drawClip(d, t, s, kTri, std::vector<uint32_t>{0, 1});
            }).find("not a multiple of 3"),
            std::string::npos);
  raster::DepthStencilSurface other(8, 8, raster::DepthFormat::D24_UNORM_S8_UINT);
  raster::Framebuffer fb = t.fb;
  fb.depth_stencil = &other;
  EXPECT_NE(errorOf([&] {
              d.draw(fb, s, std::span<const glm::vec4>(kTri), shaders::ClipPositionVertex{},
                     raster::NullFragment{});
            }).find("depth-stencil target is 8x8"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              d.draw(raster::Framebuffer{}, s, std::span<const glm::vec4>(kTri),
                     shaders::ClipPositionVertex{}, raster::NullFragment{});
            }).find("no render target"),
            std::string::npos);
  raster::Framebuffer depth_only;
  depth_only.depth_stencil = &t.ds;
  EXPECT_NE(errorOf([&] {
              d.draw(depth_only, s, std::span<const glm::vec4>(kTri), shaders::ClipPositionVertex{},
                     shaders::ConstantColor{});
            }).find("writes color target 0"),
            std::string::npos);
}

TEST(BadInput, NonFiniteVerticesDropTheirTriangleAndAreCounted) {
  Target t(16, 16);
  raster::Device d({.threads = 1, .counters = true});
  std::vector<glm::vec4> v = kTri;
  v.push_back({0, 0, NAN, 1});
  v.push_back({INFINITY, 0, 0, 1});
  v.push_back({0, 0, 0, 1});
  const raster::DrawCounters c = testing_support::drawClip(
      d, t, testing_support::coverageCountState(), v, std::vector<uint32_t>{0, 1, 2, 3, 4, 5});
  EXPECT_EQ(c.triangles_nonfinite, 1u);
  EXPECT_EQ(c.triangles_setup, 1u);
  EXPECT_EQ(t.ds.stencilAt(8, 8), 1);
}

}  // namespace
