// The top-left fill rule (D3D11 3.4.2.1) on shared, horizontal and vertical
// edges, with samples at pixel centres (docs/precision.md, "Fill rule").
#include <gtest/gtest.h>

#include "tests/support/raster_draw_helpers.hpp"

namespace {

using testing_support::Target;

std::vector<int> coverage(Target& t) {
  std::vector<int> c;
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x)
      c.push_back(t.ds.stencilAt(x, y));
  return c;
}

// A square with corners on pixel centres: (2.5, 2.5) .. (5.5, 5.5).
std::vector<glm::vec2> square(float x0, float y0, float x1, float y1, bool other_diagonal) {
  if (other_diagonal) return {{x0, y0}, {x1, y0}, {x0, y1}, {x1, y0}, {x1, y1}, {x0, y1}};
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}};
}

TEST(FillRule, TopAndLeftEdgesThroughCentresAreIncluded) {
  for (bool diag : {false, true}) {
    Target t(16, 16);
    raster::Device device({.threads = 1});
    testing_support::drawWindow(device, t, testing_support::coverageCountState(),
                                square(2.5f, 2.5f, 5.5f, 5.5f, diag));
    // Columns 2..4 (left edge x = 2.5 in, right edge x = 5.5 out), rows 2..4.
    for (int y = 0; y < 16; ++y) {
      for (int x = 0; x < 16; ++x) {
        const int expected = (x >= 2 && x <= 4 && y >= 2 && y <= 4) ? 1 : 0;
        EXPECT_EQ(t.ds.stencilAt(x, y), expected) << "pixel " << x << "," << y << " diag " << diag;
      }
    }
  }
}

TEST(FillRule, SharedDiagonalCoversEachPixelOnce) {
  // Two triangles sharing the diagonal of a square; the diagonal runs through
  // pixel centres, which must belong to exactly one of them.
  Target t(16, 16);
  raster::Device device({.threads = 1});
  testing_support::drawWindow(device, t, testing_support::coverageCountState(),
                              square(0.5f, 0.5f, 12.5f, 12.5f, false));
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      EXPECT_LE(t.ds.stencilAt(x, y), 1) << x << "," << y;
  // Diagonal pixel (6,6): on the shared edge, inside the square: covered once.
  EXPECT_EQ(t.ds.stencilAt(6, 6), 1);
}

TEST(FillRule, HorizontalEdgeTopInBottomOut) {
  // Triangle with a horizontal top edge at y = 3.5 and apex below, and its
  // mirror with a horizontal bottom edge at y = 3.5: row 3 belongs to the first.
  Target t(16, 16);
  raster::Device device({.threads = 1});
  testing_support::drawWindow(device, t, testing_support::coverageCountState(),
                              {{2.0f, 3.5f}, {12.0f, 3.5f}, {7.0f, 9.0f}});
  EXPECT_EQ(t.ds.stencilAt(7, 3), 1);  // top edge: in
  Target u(16, 16);
  testing_support::drawWindow(device, u, testing_support::coverageCountState(),
                              {{2.0f, 3.5f}, {7.0f, -2.0f}, {12.0f, 3.5f}});
  EXPECT_EQ(u.ds.stencilAt(7, 3), 0);  // bottom edge: out
  EXPECT_EQ(u.ds.stencilAt(7, 2), 1);
}

TEST(FillRule, VerticalEdgeLeftInRightOut) {
  Target t(16, 16);
  raster::Device device({.threads = 1});
  // Left edge at x = 4.5: column 4 in.
  testing_support::drawWindow(device, t, testing_support::coverageCountState(),
                              {{4.5f, 1.0f}, {10.0f, 6.0f}, {4.5f, 12.0f}});
  EXPECT_EQ(t.ds.stencilAt(4, 6), 1);
  Target u(16, 16);
  // Right edge at x = 4.5: column 4 out, column 3 in.
  testing_support::drawWindow(device, u, testing_support::coverageCountState(),
                              {{4.5f, 1.0f}, {4.5f, 12.0f}, {-1.0f, 6.0f}});
  EXPECT_EQ(u.ds.stencilAt(4, 6), 0);
  EXPECT_EQ(u.ds.stencilAt(3, 6), 1);
}

TEST(FillRule, WindingDoesNotChangeCoverage) {
  const std::vector<glm::vec2> tri = {{1.25f, 2.5f}, {13.5f, 4.0f}, {6.5f, 14.75f}};
  Target a(16, 16), b(16, 16);
  raster::Device device({.threads = 1});
  testing_support::drawWindow(device, a, testing_support::coverageCountState(), tri);
  testing_support::drawWindow(device, b, testing_support::coverageCountState(),
                              {tri[0], tri[2], tri[1]});
  EXPECT_EQ(coverage(a), coverage(b));
}

TEST(FillRule, SamplesAtPixelCentres) {
  // A triangle covering only the corner region x + y < 1 of pixel (0,0)
  // misses its centre (0.5, 0.5); one reaching just past it covers it.
  Target t(8, 8);
  raster::Device device({.threads = 1});
  testing_support::drawWindow(device, t, testing_support::coverageCountState(),
                              {{0.0f, 0.0f}, {0.99609375f, 0.0f}, {0.0f, 0.99609375f}});
  EXPECT_EQ(t.ds.stencilAt(0, 0), 0);
  testing_support::drawWindow(device, t, testing_support::coverageCountState(),
                              {{0.0f, 0.0f}, {1.00390625f, 0.0f}, {0.0f, 1.00390625f}});
  EXPECT_EQ(t.ds.stencilAt(0, 0), 1);
}

}  // namespace
