// Stencil: every op at its edges (wrap 255 -> 0 and 0 -> 255, saturation,
// masks), the masked compare, and two-sided counting over random closed
// meshes against a brute-force count of signed crossings (docs/precision.md,
// "Stencil").
#include <gtest/gtest.h>

#include <array>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "raster/depth_stencil.hpp"
#include "raster/fixed_point.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using raster::StencilOp;
using testing_support::Target;

TEST(StencilOps, EdgesOfEveryOp) {
  EXPECT_EQ(raster::applyStencilOp(StencilOp::Keep, 7, 3, 0xff), 7);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::Zero, 7, 3, 0xff), 0);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::Replace, 7, 3, 0xff), 3);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::IncrSat, 254, 0, 0xff), 255);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::IncrSat, 255, 0, 0xff), 255);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::DecrSat, 1, 0, 0xff), 0);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::DecrSat, 0, 0, 0xff), 0);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::IncrWrap, 255, 0, 0xff), 0);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::IncrWrap, 0, 0, 0xff), 1);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::DecrWrap, 0, 0, 0xff), 255);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::DecrWrap, 1, 0, 0xff), 0);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::Invert, 0x5a, 0, 0xff), 0xa5);
}

TEST(StencilOps, WriteMaskKeepsUnmaskedBits) {
  // IncrWrap of 0x0f is 0x10; with mask 0x0f only the low nibble changes: 0x00.
  EXPECT_EQ(raster::applyStencilOp(StencilOp::IncrWrap, 0x0f, 0, 0x0f), 0x00);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::Replace, 0xf0, 0x0a, 0x0f), 0xfa);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::Invert, 0x00, 0, 0x81), 0x81);
  EXPECT_EQ(raster::applyStencilOp(StencilOp::Zero, 0xff, 0, 0x00), 0xff);
}

TEST(StencilTest, ComparesMaskedReferenceWithMaskedStored) {
  raster::StencilFaceState f;
  f.func = raster::CompareFunc::Equal;
  f.ref = 0x13;
  f.read_mask = 0x0f;
  EXPECT_TRUE(raster::stencilTest(f, 0xf3));  // 0x03 == 0x03
  EXPECT_FALSE(raster::stencilTest(f, 0x14));
  f.func = raster::CompareFunc::Less;  // ref < stored
  EXPECT_TRUE(raster::stencilTest(f, 0x04));
  EXPECT_FALSE(raster::stencilTest(f, 0x03));
}

TEST(StencilCounting, WrapsThroughZeroBothWays) {
  // 256 front-facing layers wrap back to the start; one back layer goes to 255.
  Target t(8, 8);
  raster::Device d({.threads = 1});
  raster::PipelineState s;
  s.depth_stencil.stencil_test = true;
  s.depth_stencil.front.pass = StencilOp::IncrWrap;
  s.depth_stencil.back.pass = StencilOp::DecrWrap;
  const std::vector<glm::vec4> front = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {-1, 1, 0, 1}};
  const std::vector<glm::vec4> back = {{-1, -1, 0, 1}, {-1, 1, 0, 1}, {1, -1, 0, 1}};
  for (int i = 0; i < 255; ++i)
    d.draw(t.fb, s, std::span<const glm::vec4>(front), shaders::ClipPositionVertex{},
           raster::NullFragment{});
  EXPECT_EQ(t.ds.stencilAt(0, 7), 255);
  d.draw(t.fb, s, std::span<const glm::vec4>(front), shaders::ClipPositionVertex{},
         raster::NullFragment{});
  EXPECT_EQ(t.ds.stencilAt(0, 7), 0);
  d.draw(t.fb, s, std::span<const glm::vec4>(back), shaders::ClipPositionVertex{},
         raster::NullFragment{});
  EXPECT_EQ(t.ds.stencilAt(0, 7), 255);
}

// Random closed meshes: axis-aligned boxes and tetrahedra (outward-wound) in
// clip space with w = 1, many straddling the receiver at depth 0.5.
std::vector<std::array<glm::vec3, 3>> randomClosedMeshes(uint64_t seed) {
  testing_support::Pcg32 rng(seed);
  std::vector<std::array<glm::vec3, 3>> tris;
  auto coord = [&](float lo, float hi) {
    return lo + (hi - lo) * static_cast<float>(rng.range(0, 1024)) / 1024.0f;
  };
  for (int m = 0; m < 12; ++m) {
    const glm::vec3 c(coord(-0.8f, 0.8f), coord(-0.8f, 0.8f), coord(-0.6f, 0.6f));
    const glm::vec3 r(coord(0.05f, 0.4f), coord(0.05f, 0.4f), coord(0.05f, 0.4f));
    if (rng.next() & 1) {
      glm::vec3 p[8];
      for (int i = 0; i < 8; ++i)
        p[i] = c + glm::vec3(i & 1 ? r.x : -r.x, i & 2 ? r.y : -r.y, i & 4 ? r.z : -r.z);
      // Faces as quads (a, b, c, d) counter-clockwise seen from outside.
      const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
      for (const auto& f : q) {
        tris.push_back({p[f[0]], p[f[1]], p[f[2]]});
        tris.push_back({p[f[0]], p[f[2]], p[f[3]]});
      }
    } else {
      glm::vec3 p[4];
      for (auto& v : p)
        v = c + glm::vec3(coord(-r.x, r.x), coord(-r.y, r.y), coord(-r.z, r.z));
      const int f[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
      for (const auto& t : f) {
        std::array<glm::vec3, 3> tri{p[t[0]], p[t[1]], p[t[2]]};
        const glm::vec3 opposite = p[0] + p[1] + p[2] + p[3] - tri[0] - tri[1] - tri[2];
        const glm::vec3 n = glm::cross(tri[1] - tri[0], tri[2] - tri[0]);
        if (glm::dot(n, opposite - tri[0]) > 0.0f) std::swap(tri[1], tri[2]);  // outward
        tris.push_back(tri);
      }
    }
  }
  return tris;
}

TEST(StencilCounting, TwoSidedCountEqualsSignedCrossingsInFrontOfReceiver) {
  const int w = 64, h = 64;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const auto tris = randomClosedMeshes(seed);
    Target t(w, h);
    raster::Device d({.threads = 2});
    // Receiver: full screen at NDC z = 0 (window 0.5).
    raster::PipelineState pre;
    pre.depth_stencil.depth_test = true;
    pre.depth_stencil.depth_write = true;
    const std::vector<glm::vec4> recv = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1},
                                         {-1, -1, 0, 1}, {1, 1, 0, 1},  {-1, 1, 0, 1}};
    d.draw(t.fb, pre, std::span<const glm::vec4>(recv), shaders::ClipPositionVertex{},
           raster::NullFragment{});
    raster::PipelineState s;
    s.depth_stencil.depth_test = true;
    s.depth_stencil.depth_func = raster::CompareFunc::Less;
    s.depth_stencil.stencil_test = true;
    s.depth_stencil.front.pass = StencilOp::IncrWrap;
    s.depth_stencil.back.pass = StencilOp::DecrWrap;
    std::vector<glm::vec4> clip;
    for (const auto& tri : tris)
      for (const auto& p : tri)
        clip.emplace_back(p, 1.0f);
    d.draw(t.fb, s, std::span<const glm::vec4>(clip), shaders::ClipPositionVertex{},
           raster::NullFragment{});

    // Brute force: along each pixel's ray, +1 for every front face crossed in
    // front of the receiver, -1 for every back face (exact 2D inside tests on
    // the snapped vertices with the top-left rule; depth of the crossing in double).
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        int count = 0;
        bool near_tie = false;  // a crossing within 2^-20 of the receiver: either answer is right
        const int64_t px = raster::pixelCenterFixed(x), py = raster::pixelCenterFixed(y);
        for (const auto& tri : tris) {
          int64_t X[3], Y[3];
          double Z[3];
          for (int k = 0; k < 3; ++k) {
            X[k] = raster::snapToFixed(tri[k].x * (w / 2.0f) + w / 2.0f);
            Y[k] = raster::snapToFixed(tri[k].y * (-h / 2.0f) + h / 2.0f);
            Z[k] = tri[k].z * 0.5 + 0.5;
          }
          const int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
          if (area == 0) continue;
          const int sign = area > 0 ? 1 : -1;
          bool inside = true;
          double b[3];
          for (int k = 0; k < 3; ++k) {
            const int i = (k + 1) % 3, j = (k + 2) % 3;  // edge i -> j, opposite k
            int64_t dx = X[j] - X[i], dy = Y[j] - Y[i];
            const int64_t e = sign * (dx * (py - Y[i]) - dy * (px - X[i]));
            if (sign < 0) dx = -dx, dy = -dy;
            const bool top_left = dy < 0 || (dy == 0 && dx > 0);
            inside &= e > 0 || (e == 0 && top_left);
            b[k] = static_cast<double>(e) / static_cast<double>(sign * area);
          }
          if (!inside) continue;
          const double z = b[0] * Z[0] + b[1] * Z[1] + b[2] * Z[2];
          near_tie |= std::abs(z - 0.5) < 0x1p-20;
          if (z >= 0.5) continue;      // behind (or on) the receiver
          count += area < 0 ? 1 : -1;  // screen-clockwise area < 0: CCW in NDC, front
        }
        if (near_tie) continue;
        ASSERT_EQ(t.ds.stencilAt(x, y), static_cast<uint8_t>(count))
            << "seed " << seed << " pixel " << x << "," << y;
      }
    }
  }
}

}  // namespace
