// Snapping of window coordinates to 16.8 fixed point, round-to-nearest-even
// (docs/precision.md, "Snapping").
#include <gtest/gtest.h>

#include "raster/fixed_point.hpp"
#include "raster/setup_triangle.hpp"

namespace {

TEST(Snapping, ExactValuesAreUnchanged) {
  EXPECT_EQ(raster::snapToFixed(0.0f), 0);
  EXPECT_EQ(raster::snapToFixed(1.0f), 256);
  EXPECT_EQ(raster::snapToFixed(3.5f), 896);
  EXPECT_EQ(raster::snapToFixed(-2.25f), -576);
  EXPECT_EQ(raster::snapToFixed(1.0f / 256.0f), 1);
}

TEST(Snapping, TiesRoundToEven) {
  // x = (k + 0.5) / 256 lies half-way between two fixed-point values.
  EXPECT_EQ(raster::snapToFixed(0.5f / 256.0f), 0);
  EXPECT_EQ(raster::snapToFixed(1.5f / 256.0f), 2);
  EXPECT_EQ(raster::snapToFixed(2.5f / 256.0f), 2);
  EXPECT_EQ(raster::snapToFixed(3.5f / 256.0f), 4);
  EXPECT_EQ(raster::snapToFixed(-0.5f / 256.0f), 0);
  EXPECT_EQ(raster::snapToFixed(-1.5f / 256.0f), -2);
  EXPECT_EQ(raster::snapToFixed(100.5f / 256.0f + 10.0f), 2660);  // 2660.5 -> 2660
  EXPECT_EQ(raster::snapToFixed(101.5f / 256.0f + 10.0f), 2662);  // 2661.5 -> 2662
}

TEST(Snapping, JustOffTiesRoundToNearest) {
  const float tie = 0.5f / 256.0f;
  EXPECT_EQ(raster::snapToFixed(std::nextafter(tie, 1.0f)), 1);
  EXPECT_EQ(raster::snapToFixed(std::nextafter(tie, 0.0f)), 0);
}

TEST(Snapping, PixelCentresAreHalfIntegers) {
  EXPECT_EQ(raster::pixelCenterFixed(0), 128);
  EXPECT_EQ(raster::pixelCenterFixed(7), 7 * 256 + 128);
  EXPECT_EQ(raster::pixelCenterFixed(-1), -128);
}

TEST(Snapping, ViewportTransformThenSnap) {
  // 256 x 256 viewport: window = ndc * 128 + 128, y flipped.
  raster::WindowTransform t{};
  t.sx = 128.0f, t.tx = 128.0f, t.sy = -128.0f, t.ty = 128.0f, t.sz = 0.5f, t.tz = 0.5f;
  const float clip[4] = {0.5f, 0.5f, 0.0f, 1.0f};
  const raster::WindowVertex v = raster::toWindow(clip, t);
  EXPECT_EQ(v.x, 192 * 256);
  EXPECT_EQ(v.y, 64 * 256);
  EXPECT_EQ(v.z, 0.5f);
  // The divide is a true IEEE division, then the transform: x/w = 1/3.
  const float clip2[4] = {1.0f, 0.0f, 0.0f, 3.0f};
  const raster::WindowVertex v2 = raster::toWindow(clip2, t);
  EXPECT_EQ(v2.x, raster::snapToFixed((1.0f / 3.0f) * 128.0f + 128.0f));
  // By hand: fl(1/3) * 128 = 42.6666679..., + 128 rounds to 170.66667175 (ulp 2^-16),
  // * 256 = 43690.668 -> 43691.
  EXPECT_EQ(v2.x, 43691);
}

}  // namespace
