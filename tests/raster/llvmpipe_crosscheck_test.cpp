// Cross-checks raster/ against Mesa's llvmpipe (through OSMesa), a
// rasterizer nobody here wrote: coverage and stencil counts must match pixel
// for pixel, depth within the bound docs/precision.md derives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "pipeline/scene/bunny_plane.hpp"
#include "raster/device.hpp"
#include "shaders_cpp/basic.hpp"
#include "tests/support/osmesa_peer.hpp"
#include "tests/support/random_triangles.hpp"

namespace {

using testing_support::TriangleKind;

struct Comparison {
  size_t differing = 0;
  int first_x = -1, first_y = -1;
  int64_t max_abs = 0;
};

template <class A, class B>
Comparison compareBuffers(const A& ours, const B& theirs, int width, int channels) {
  Comparison c;
  for (size_t i = 0; i < ours.size(); ++i) {
    const int64_t d = static_cast<int64_t>(ours[i]) - static_cast<int64_t>(theirs[i]);
    if (d != 0) {
      if (c.differing++ == 0) {
        c.first_x = static_cast<int>((i / channels) % width);
        c.first_y = static_cast<int>((i / channels) / width);
      }
      c.max_abs = std::max(c.max_abs, d < 0 ? -d : d);
    }
  }
  return c;
}

std::string describe(const Comparison& c) {
  return std::to_string(c.differing) + " values differ, first at (" + std::to_string(c.first_x) +
         ", " + std::to_string(c.first_y) + "), largest difference " + std::to_string(c.max_abs);
}

// Distinct flat colour per triangle: (i+1) in base 255 over RGB.
std::vector<glm::vec4> idColors(const testing_support::TriangleSet& set) {
  std::vector<glm::vec4> colors(set.clip.size());
  for (size_t t = 0; t * 3 < set.indices.size(); ++t) {
    const uint32_t id = static_cast<uint32_t>(t + 1);
    const glm::vec4 c(static_cast<float>(id % 255) / 255.0f,
                      static_cast<float>((id / 255) % 255) / 255.0f,
                      static_cast<float>((id / 65025) % 255) / 255.0f, 1.0f);
    for (int k = 0; k < 3; ++k)
      colors[set.indices[t * 3 + k]] = c;
  }
  return colors;
}

// Re-indexes so that every triangle owns its three vertices (flat ID colours).
testing_support::TriangleSet unshare(const testing_support::TriangleSet& set) {
  testing_support::TriangleSet out;
  for (uint32_t i : set.indices) {
    out.indices.push_back(static_cast<uint32_t>(out.clip.size()));
    out.clip.push_back(set.clip[i]);
  }
  return out;
}

struct Buffers {
  std::vector<uint8_t> color;
  std::vector<uint32_t> depth;
  std::vector<uint8_t> stencil;
};

Buffers renderOurs(
    int w, int h,
    const std::vector<std::pair<raster::PipelineState, const testing_support::TriangleSet*>>& draws,
    const std::vector<std::vector<glm::vec4>>& colors) {
  raster::Device device({.threads = 2});
  raster::ColorSurface color(w, h);
  raster::DepthStencilSurface ds(w, h, raster::DepthFormat::D24_UNORM_S8_UINT);
  color.clear({0, 0, 0, 0});
  ds.clear(1.0f, 0);
  raster::Framebuffer fb;
  fb.color[0] = &color;
  fb.depth_stencil = &ds;
  for (size_t d = 0; d < draws.size(); ++d) {
    std::vector<shaders::ColoredVertex> v;
    for (size_t i = 0; i < draws[d].second->clip.size(); ++i) {
      v.push_back({draws[d].second->clip[i], colors[d].empty() ? glm::vec4(1.0f) : colors[d][i]});
    }
    device.draw(fb, draws[d].first, std::span<const shaders::ColoredVertex>(v),
                std::span<const uint32_t>(draws[d].second->indices),
                shaders::ColoredVertexProgram{}, shaders::InterpolatedColor{});
  }
  return {std::vector<uint8_t>(color.bytes().begin(), color.bytes().end()),
          std::vector<uint32_t>(ds.depthKeys().begin(), ds.depthKeys().end()),
          std::vector<uint8_t>(ds.stencil().begin(), ds.stencil().end())};
}

Buffers renderPeer(
    int w, int h,
    const std::vector<std::pair<raster::PipelineState, const testing_support::TriangleSet*>>& draws,
    const std::vector<std::vector<glm::vec4>>& colors) {
  peer::OsMesaPeer gl(w, h);
  const uint8_t black[4] = {0, 0, 0, 0};
  gl.clear(black, 1.0f, 0);
  for (size_t d = 0; d < draws.size(); ++d) {
    gl.draw(draws[d].first, draws[d].second->clip, colors[d], draws[d].second->indices);
  }
  gl.finish();
  return {gl.readColor(), gl.readDepth24(), gl.readStencil()};
}

raster::PipelineState countingState() {
  raster::PipelineState s;
  s.depth_stencil.stencil_test = true;
  s.depth_stencil.front.pass = raster::StencilOp::IncrWrap;
  s.depth_stencil.back.pass = raster::StencilOp::IncrWrap;
  return s;
}

class Coverage : public ::testing::TestWithParam<TriangleKind> {};

TEST_P(Coverage, MatchesLlvmpipe) {
  const int w = 256, h = 256;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const auto set = unshare(testing_support::randomTriangles(GetParam(), seed, w, h, 200));
    const std::vector<std::vector<glm::vec4>> colors{idColors(set)};
    const std::vector<std::pair<raster::PipelineState, const testing_support::TriangleSet*>> draws{
        {countingState(), &set}};
    const Buffers ours = renderOurs(w, h, draws, colors);
    const Buffers theirs = renderPeer(w, h, draws, colors);
    EXPECT_EQ(compareBuffers(ours.stencil, theirs.stencil, w, 1).differing, 0u)
        << "seed " << seed << " stencil coverage counts: "
        << describe(compareBuffers(ours.stencil, theirs.stencil, w, 1));
    EXPECT_EQ(compareBuffers(ours.color, theirs.color, w, 4).differing, 0u)
        << "seed " << seed
        << " last-writer colour: " << describe(compareBuffers(ours.color, theirs.color, w, 4));
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, Coverage,
                         ::testing::Values(TriangleKind::General, TriangleKind::Slivers,
                                           TriangleKind::Tiny, TriangleKind::Huge,
                                           TriangleKind::PixelCenters, TriangleKind::SharedEdges,
                                           TriangleKind::Unsnapped),
                         [](const auto& info) { return testing_support::toString(info.param); });

}  // namespace

namespace {

struct DepthStats {
  size_t compared = 0, differing = 0;
  int64_t max_abs = 0;
};

DepthStats depthStats(const std::vector<uint32_t>& ours, const std::vector<uint32_t>& theirs) {
  DepthStats s;
  for (size_t i = 0; i < ours.size(); ++i) {
    ++s.compared;
    const int64_t d = static_cast<int64_t>(ours[i]) - static_cast<int64_t>(theirs[i]);
    if (d != 0) ++s.differing, s.max_abs = std::max(s.max_abs, d < 0 ? -d : d);
  }
  return s;
}

// Depth gradient |dz/dx| + |dz/dy| of a triangle in D24 units per pixel.
double depthGradient(const testing_support::TriangleSet& set, size_t tri, int w, int h) {
  double x[3], y[3], z[3];
  for (int k = 0; k < 3; ++k) {
    const glm::vec4 p = set.clip[set.indices[tri * 3 + k]];
    x[k] = (p.x / p.w + 1.0) * w / 2, y[k] = (1.0 - p.y / p.w) * h / 2;
    z[k] = (p.z / p.w * 0.5 + 0.5) * raster::kDepth24Max;
  }
  const double area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);
  const double dzdx = ((z[1] - z[0]) * (y[2] - y[0]) - (z[2] - z[0]) * (y[1] - y[0])) / area;
  const double dzdy = ((z[2] - z[0]) * (x[1] - x[0]) - (z[1] - z[0]) * (x[2] - x[0])) / area;
  return std::abs(dzdx) + std::abs(dzdy);
}

// llvmpipe interpolates depth in float from the unsnapped vertices, raster in
// double from the snapped ones (docs/precision.md, "The peer"): the two differ
// by a few units plus the depth change over half a sub-pixel step, as if
// llvmpipe's samples sat up to 1/512 pixel away from raster's. The bound
// tested is |ours - llvmpipe| <= 8 + G / 512 D24 units, G = |dz/dx| + |dz/dy|.
TEST(DepthCrossCheck, RandomTrianglesWithinBoundOfLlvmpipe) {
  const int w = 256, h = 256;
  raster::PipelineState s;
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = true;
  s.depth_stencil.depth_func =
      raster::CompareFunc::Always;  // depth = last writer: pure interpolation
  for (TriangleKind kind : {TriangleKind::General, TriangleKind::Slivers, TriangleKind::Unsnapped,
                            TriangleKind::SharedEdges}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const auto set = unshare(testing_support::randomTriangles(kind, seed, w, h, 100));
      const std::vector<std::vector<glm::vec4>> colors{idColors(set)};
      const std::vector<std::pair<raster::PipelineState, const testing_support::TriangleSet*>>
          draws{{s, &set}};
      const Buffers ours = renderOurs(w, h, draws, colors);
      const Buffers theirs = renderPeer(w, h, draws, colors);
      ASSERT_EQ(compareBuffers(ours.color, theirs.color, w, 4).differing, 0u);
      size_t differing = 0, outside = 0;
      int64_t max_abs = 0;
      double worst_ratio = 0.0;
      for (size_t i = 0; i < ours.depth.size(); ++i) {
        const int64_t d =
            std::abs(static_cast<int64_t>(ours.depth[i]) - static_cast<int64_t>(theirs.depth[i]));
        if (d == 0) continue;
        ++differing;
        max_abs = std::max(max_abs, d);
        const uint8_t* c = &ours.color[i * 4];
        const size_t id = c[0] + 255u * c[1] + 65025u * c[2];
        const double g = depthGradient(set, id - 1, w, h);
        worst_ratio = std::max(worst_ratio, (static_cast<double>(d) - 8.0) / g);
        outside += static_cast<double>(d) > 8.0 + g / 512.0;
      }
      std::printf(
          "%s seed %llu: %zu of %zu depth values differ, largest %lld D24 units, "
          "largest (diff - 8) / gradient %.5f\n",
          testing_support::toString(kind).c_str(), (unsigned long long)seed, differing,
          ours.depth.size(), (long long)max_abs, worst_ratio);
      EXPECT_EQ(outside, 0u) << "depth values outside 8 + G/512 units of llvmpipe's";
    }
  }
}

// Records, per pixel, the smallest |fragment depth - stored depth| in D24
// units over all fragments drawn there: how close the depth test came to a tie.
struct DepthGapRecorder {
  static constexpr raster::FragmentTraits traits{};
  const uint32_t* stored;
  uint32_t* gap;
  int width;
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<0>&) const {
    const size_t i = static_cast<size_t>(in.y) * width + in.x;
    const int64_t d = static_cast<int64_t>(raster::depth24FromFloat(in.z)) - stored[i];
    gap[i] = std::min<uint32_t>(gap[i], static_cast<uint32_t>(d < 0 ? -d : d));
  }
};

TEST(BunnyPlaneCrossCheck, ShadowVolumeStencilMatchesLlvmpipe) {
  const pipeline::BunnyPlaneScene scene = pipeline::makeBunnyPlane(512, 512);
  const int w = scene.width, h = scene.height;
  const raster::PipelineState a = pipeline::depthPrepassState(false);
  const raster::PipelineState b = pipeline::zpassShadowVolumeState(false);
  const testing_support::TriangleSet bunny{scene.bunny.clip, scene.bunny.indices};
  const testing_support::TriangleSet ground{scene.ground.clip, scene.ground.indices};
  const testing_support::TriangleSet quads{scene.shadow_quads.clip, scene.shadow_quads.indices};
  const std::vector<std::pair<raster::PipelineState, const testing_support::TriangleSet*>> draws{
      {a, &bunny}, {a, &ground}, {b, &quads}};
  const std::vector<std::vector<glm::vec4>> colors(3);
  const Buffers ours = renderOurs(w, h, draws, colors);
  const Buffers theirs = renderPeer(w, h, draws, colors);
  const DepthStats d = depthStats(ours.depth, theirs.depth);
  const Comparison st = compareBuffers(ours.stencil, theirs.stencil, w, 1);
  size_t shadowed = 0;
  for (uint8_t v : ours.stencil)
    shadowed += v != 0;
  std::printf(
      "bunny_plane 512x512: %zu depth values differ (largest %lld D24 units); stencil: %s; "
      "%zu pixels in shadow\n",
      d.differing, (long long)d.max_abs, describe(st).c_str(), shadowed);
  // A stencil count can differ only where a volume's fragment and the stored
  // surface depth are a near-tie: within the depth bound of the two renderers.
  std::vector<uint32_t> gap(ours.depth.size(), UINT32_MAX);
  {
    raster::Device device({.threads = 2});
    raster::DepthStencilSurface ds(w, h, raster::DepthFormat::D24_UNORM_S8_UINT);
    ds.clear(1.0f, 0);
    raster::Framebuffer fb;
    fb.depth_stencil = &ds;
    raster::PipelineState all;  // no tests: every fragment of every quad reaches the recorder
    device.draw(fb, all, std::span<const glm::vec4>(quads.clip),
                std::span<const uint32_t>(quads.indices), shaders::ClipPositionVertex{},
                DepthGapRecorder{ours.depth.data(), gap.data(), w});
  }
  uint32_t worst_gap = 0;
  for (size_t i = 0; i < gap.size(); ++i) {
    if (ours.stencil[i] != theirs.stencil[i]) worst_gap = std::max(worst_gap, gap[i]);
  }
  std::printf("largest near-tie gap at a differing stencil pixel: %u D24 units\n", worst_gap);
  EXPECT_LE(int64_t{worst_gap}, d.max_abs) << "a stencil difference away from any depth near-tie";
  EXPECT_LE(st.differing, shadowed / 100) << describe(st);
  EXPECT_LE(d.max_abs, 128);
}

}  // namespace
