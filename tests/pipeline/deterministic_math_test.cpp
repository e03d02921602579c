// The libm replacements (docs/precision.md, "Deterministic math"): exact at
// the points where the true value is representable, within 2 ulp elsewhere.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/geometry/deterministic_math.hpp"

namespace {

using pipeline::deterministicSinCos;
using pipeline::kPi;

TEST(DeterministicMath, SinCosAtTheQuadrantPoints) {
  EXPECT_EQ(deterministicSinCos(0.0).sin, 0.0);
  EXPECT_EQ(deterministicSinCos(0.0).cos, 1.0);
  // k = 1: sin = cos(r), cos = -sin(r) with r = pi/2 - fl(pi/2) folded in.
  EXPECT_EQ(deterministicSinCos(kPi / 2).sin, 1.0);
  EXPECT_EQ(deterministicSinCos(kPi / 2).cos, 6.123233995736766e-17);  // -sin(-6.1e-17)
  EXPECT_EQ(deterministicSinCos(kPi).sin, 1.2246467991473532e-16);
  EXPECT_EQ(deterministicSinCos(kPi).cos, -1.0);
  EXPECT_EQ(deterministicSinCos(-kPi / 2).sin, -1.0);
}

TEST(DeterministicMath, SinCosWithinTwoUlpOnTheUsedRange) {
  for (int i = -3600; i <= 3600; ++i) {
    const double x = pipeline::degreesToRadians(i * 0.1);
    const auto sc = deterministicSinCos(x);
    EXPECT_LE(std::fabs(sc.sin - std::sin(x)), 2 * std::ldexp(1.0, -52)) << x;
    EXPECT_LE(std::fabs(sc.cos - std::cos(x)), 2 * std::ldexp(1.0, -52)) << x;
  }
  // sin 30 degrees: 0.5 to within an ulp of 0.5.
  EXPECT_NEAR(deterministicSinCos(kPi / 6).sin, 0.5, std::ldexp(1.0, -53));
}

TEST(DeterministicMath, TanMatchesOnTheFieldOfViewRange) {
  EXPECT_EQ(pipeline::deterministicTan(0.0), 0.0);
  for (int d = 1; d < 179; ++d) {
    const double x = pipeline::degreesToRadians(d) / 2;
    // Above ~150 degrees tan is ill-conditioned (d tan / dx = 1 + tan^2 amplifies the
    // rounding of x), so the two evaluations may part by more ulps there.
    const double rel = d <= 150 ? 4e-16 : 2e-14;
    EXPECT_NEAR(pipeline::deterministicTan(x), std::tan(x), rel * std::fabs(std::tan(x))) << d;
  }
}

TEST(DeterministicMath, Atan2WithinTwoUlpOfPiAndExactAtTheAxes) {
  using pipeline::deterministicAtan2;
  EXPECT_EQ(deterministicAtan2(0.0, 0.0), 0.0);
  EXPECT_EQ(deterministicAtan2(0.0, 1.0), 0.0);
  EXPECT_EQ(deterministicAtan2(1.0, 0.0), kPi / 2);
  EXPECT_EQ(deterministicAtan2(0.0, -1.0), kPi);
  EXPECT_EQ(deterministicAtan2(-1.0, 0.0), -kPi / 2);
  EXPECT_NEAR(deterministicAtan2(1.0, 1.0), kPi / 4, std::ldexp(1.0, -53));
  EXPECT_NEAR(deterministicAtan2(-1.0, -1.0), -3 * kPi / 4, std::ldexp(1.0, -51));
  for (int i = -2000; i <= 2000; ++i) {
    const double y = std::sin(i * 0.00157) * (7.5 + i % 7),
                 x = std::cos(i * 0.00157) * (7.5 + i % 7);
    const double want = std::atan2(y, x);
    // The folds pi/2 - a and pi - a cost an ulp of pi each: 2^-50 absolute.
    EXPECT_LE(std::fabs(deterministicAtan2(y, x) - want), std::ldexp(1.0, -50));
  }
}

}  // namespace
