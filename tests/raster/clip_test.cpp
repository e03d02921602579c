// Homogeneous clipping: outcodes, vertices at infinity (w = 0), triangles
// crossing the eye plane, and watertightness across clipped shared edges
// (docs/precision.md, "Clipping").
#include <gtest/gtest.h>

#include <cmath>

#include "raster/clip.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using testing_support::Target;

raster::ClipPlanes planes() {
  return {-256.0f, 256.0f, -256.0f, 256.0f, raster::ClipDepth::NegativeOneToOne, false};
}

TEST(ClipOutcode, NamesThePlanesAVertexIsOutside) {
  const raster::ClipPlanes p = planes();
  const float inside[4] = {0.5f, -0.5f, 0.0f, 1.0f};
  const float behind_near[4] = {0.0f, 0.0f, -2.0f, 1.0f};
  const float beyond_far[4] = {0.0f, 0.0f, 2.0f, 1.0f};
  const float at_infinity[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  const float far_right[4] = {300.0f, 0.0f, 0.0f, 1.0f};
  EXPECT_EQ(raster::clipOutcode(inside, p), 0u);
  EXPECT_EQ(raster::clipOutcode(behind_near, p), 1u << 0);
  EXPECT_EQ(raster::clipOutcode(beyond_far, p), 1u << 1);
  EXPECT_EQ(raster::clipOutcode(at_infinity, p), 1u << 6);
  EXPECT_EQ(raster::clipOutcode(far_right, p), 1u << 3);
  raster::ClipPlanes clamp = p;
  clamp.depth_clamp = true;  // no near/far planes
  EXPECT_EQ(raster::clipOutcode(behind_near, clamp), 0u);
}

TEST(Clip, SharedEdgeIntersectionIsIdenticalFromBothSides) {
  const raster::ClipPlanes p = planes();
  const float a[4] = {-0.5f, 0.1f, -3.0f, 1.0f}, b[4] = {0.7f, 0.3f, 0.5f, 1.0f};
  const float c[4] = {0.2f, -0.9f, 0.25f, 1.0f}, d[4] = {0.1f, 0.8f, 0.1f, 1.0f};
  float out1[raster::kMaxClippedVertices * 4], out2[raster::kMaxClippedVertices * 4];
  const float* t1[3] = {a, b, c};
  const float* t2[3] = {b, a, d};  // the edge a-b traversed the other way
  const int n1 = raster::clipTriangle(t1, 1u, 4, p, out1);
  const int n2 = raster::clipTriangle(t2, 1u, 4, p, out2);
  ASSERT_GE(n1, 3);
  ASSERT_GE(n2, 3);
  // Both polygons contain the same intersection point of a-b with the near plane.
  int matches = 0;
  for (int i = 0; i < n1; ++i)
    for (int j = 0; j < n2; ++j)
      matches += std::equal(out1 + 4 * i, out1 + 4 * i + 4, out2 + 4 * j) ? 1 : 0;
  EXPECT_GE(matches, 2);  // b itself and the intersection point
}

TEST(Clip, VerticesAtInfinityProjectToTheirVanishingDirection) {
  // A = (-0.5, -0.5), B = (0.5, -0.5) and C = (0, 1, 0, 0), the point at
  // infinity in direction +y: the triangle is the strip x in [-0.5, 0.5],
  // y > -0.5 in NDC, i.e. columns 64..191 and rows 0..191 of a 256 x 256 target.
  Target t(256, 256);
  raster::Device d({.threads = 1, .counters = true});
  raster::PipelineState s = testing_support::coverageCountState();
  s.rasterizer.depth_clamp = true;  // z = 0 at w = 0 must not be clipped by far
  const std::vector<glm::vec4> v = {{-0.5f, -0.5f, 0, 1}, {0.5f, -0.5f, 0, 1}, {0, 1, 0, 0}};
  const raster::DrawCounters c =
      testing_support::drawClip(d, t, s, v, std::vector<uint32_t>{0, 1, 2});
  EXPECT_EQ(c.triangles_clipped, 1u);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      ASSERT_EQ(t.ds.stencilAt(x, y), (x >= 64 && x < 192 && y < 192) ? 1 : 0) << x << "," << y;
}

// A 10 x 10 ground grid at y = -1 under a perspective camera at the origin
// looking down -z, reaching behind the eye (z in [-10, 10]): every triangle
// near the eye crosses the eye plane and is clipped by the near plane.
TEST(Clip, GroundThroughTheEyePlaneIsWatertightAndMatchesRayCasting) {
  const int w = 128, h = 128;
  const double n = 0.1, f = 100.0;
  auto project = [&](double x, double y, double z) {
    // gluPerspective(90 degrees, 1, n, f): cot = 1.
    return glm::vec4(static_cast<float>(x), static_cast<float>(y),
                     static_cast<float>((f + n) / (n - f) * z + 2 * f * n / (n - f)),
                     static_cast<float>(-z));
  };
  std::vector<glm::vec4> clip;
  std::vector<uint32_t> idx;
  const int N = 10;
  for (int j = 0; j <= N; ++j)
    for (int i = 0; i <= N; ++i)
      clip.push_back(project(-10.0 + 2.0 * i, -1.0, -10.0 + 2.0 * j));
  for (int j = 0; j < N; ++j) {
    for (int i = 0; i < N; ++i) {
      const uint32_t a = j * (N + 1) + i, b = a + 1, c = a + N + 1, d = c + 1;
      idx.insert(idx.end(), {a, c, d, a, d, b});
    }
  }
  Target t(w, h);
  raster::Device dev({.threads = 2, .counters = true});
  const raster::DrawCounters c =
      testing_support::drawClip(dev, t, testing_support::coverageCountState(), clip, idx);
  EXPECT_GT(c.triangles_clipped, 0u);
  // Ray through pixel centre (x, y): direction (ndc_x, ndc_y, -1); it hits the
  // ground y = -1 at t = 1 / -ndc_y when ndc_y < 0, at depth t <= f within the grid.
  size_t mismatches = 0, covered = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int count = t.ds.stencilAt(x, y);
      ASSERT_LE(count, 1) << "pixel " << x << "," << y << " covered twice";
      covered += count;
      const double nx = 2.0 * (x + 0.5) / w - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / h;
      bool hit = false;
      if (ny < 0.0) {
        const double tt = -1.0 / ny;
        hit = std::abs(nx * tt) <= 10.0 && tt <= 10.0;
      }
      mismatches += hit != (count == 1);
    }
  }
  EXPECT_GT(covered, static_cast<size_t>(w * h / 3));
  // Only pixels whose centres lie within a sub-pixel of the grid's outline may differ.
  EXPECT_LE(mismatches, static_cast<size_t>(2 * w));
}

}  // namespace

namespace {

// Under depth clamp only the guard band and w > 0 bound a triangle through
// the eye plane. Whatever the triangle, every clipped vertex must land inside
// the guard band (|x|, |y| <= G w with w > 0), so its window position stays
// a few thousand pixels from the screen and snapping to 24.8 fixed point is
// defined. Found by UBSan when wedge solids (which hold the eye) were
// drawn: with d(O) tiny against d(I), a cut's t rounds to 1 in float and the
// cut point is the outside vertex itself (here w = 0 with x = 4e-14), so it
// reached the snap as x / 0. Cut points are now put onto their plane.
TEST(Clip, TrianglesThroughTheEyePlaneStayInTheGuardBandUnderDepthClamp) {
  raster::ClipPlanes p = planes();
  p.depth_clamp = true;
  uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>(static_cast<double>(state >> 11) / 9007199254740992.0 * 2.0 - 1.0);
  };
  float out[raster::kMaxClippedVertices * 4];
  int clipped = 0;
  for (int n = 0; n < 20000; ++n) {
    float v[3][4];
    for (auto& vertex : v) {
      for (int c = 0; c < 3; ++c)
        vertex[c] = 4.0f * next();
      vertex[3] = 2.0f * next();  // behind and in front of the eye
    }
    if (n % 4 == 0) v[n / 4 % 3][3] = 0.0f;  // a vertex exactly in the eye plane
    const float* in[3] = {v[0], v[1], v[2]};
    const uint32_t mask =
        raster::clipOutcode(v[0], p) | raster::clipOutcode(v[1], p) | raster::clipOutcode(v[2], p);
    const int k = raster::clipTriangle(in, mask, 4, p, out);
    clipped += k > 0;
    for (int i = 0; i < k; ++i) {
      const float* q = out + 4 * i;
      ASSERT_GT(q[3], 0.0f) << n;
      ASSERT_LE(std::fabs(q[0] / q[3]), 2.0f * 256.0f) << n << ": x " << q[0] << " w " << q[3];
      ASSERT_LE(std::fabs(q[1] / q[3]), 2.0f * 256.0f) << n << ": y " << q[1] << " w " << q[3];
    }
  }
  EXPECT_GT(clipped, 5000);
  // The case UBSan found: a vertex in the eye plane, a hair off the axis.
  // Every cut against it has t = 1 in float (d(O) ~ 4e-14 against d(I) ~ 1).
  const float a[4] = {4.31077801e-14f, 0.0f, -0.100100085f, 0.0f};
  const float b[4] = {0.5f, 0.2f, 0.3f, 1.0f}, c[4] = {-0.3f, 0.4f, 0.2f, 1.2f};
  const float* in[3] = {a, b, c};
  const uint32_t mask =
      raster::clipOutcode(a, p) | raster::clipOutcode(b, p) | raster::clipOutcode(c, p);
  const int k = raster::clipTriangle(in, mask, 4, p, out);
  ASSERT_GE(k, 3);
  for (int i = 0; i < k; ++i) {
    const float* q = out + 4 * i;
    ASSERT_GT(q[3], 0.0f);
    EXPECT_LE(std::fabs(q[0] / q[3]), 2.0f * 256.0f) << q[0] << " " << q[3];
    EXPECT_LE(std::fabs(q[1] / q[3]), 2.0f * 256.0f) << q[1] << " " << q[3];
  }
}

}  // namespace
