// Deterministic replacements for the libm functions the pipeline needs
// (DESIGN.md rule 2): built from +, -, *, / and sqrt only, which IEEE rounds
// correctly, so every machine and libc computes the same last bit.
#pragma once

#include <cmath>

namespace pipeline {

inline constexpr double kPi = 3.14159265358979323846;

// tan(x) for |x| < pi/2 by Lambert's continued fraction, evaluated bottom-up
// with 24 terms: converges to below 1 ulp of a double for |x| <= 1.5.
inline double deterministicTan(double x) {
  const double x2 = x * x;
  double d = 49.0;  // 2k + 1 for k = 24
  for (int k = 23; k >= 0; --k)
    d = (2.0 * k + 1.0) - x2 / d;
  return x / d;
}

}  // namespace pipeline

namespace pipeline {

// sin and cos of x (radians, |x| < 2^20) from + - * / only: x reduced to
// r in [-pi/4, pi/4] around the nearest multiple k of pi/2 (pi/2 split in
// two parts so the reduction stays exact to ~1e-16 for these arguments),
// then Taylor series to degree 21/22, below 1 ulp on that interval.
struct SinCos {
  double sin, cos;
};
inline SinCos deterministicSinCos(double x) {
  constexpr double kHalfPiHi = 1.5707963267948966;     // nearest double to pi/2
  constexpr double kHalfPiLo = 6.123233995736766e-17;  // pi/2 - kHalfPiHi
  const double kd = x / kHalfPiHi;
  const long long k = static_cast<long long>(kd < 0 ? kd - 0.5 : kd + 0.5);
  const double r = (x - static_cast<double>(k) * kHalfPiHi) - static_cast<double>(k) * kHalfPiLo;
  const double r2 = r * r;
  double s = 0.0, c = 0.0;
  for (int n = 10; n >= 0; --n) {  // sin: r * sum (-1)^n r^2n / (2n+1)!
    s = 1.0 - s * r2 / ((2.0 * n + 2.0) * (2.0 * n + 3.0));
  }
  s *= r;
  for (int n = 10; n >= 0; --n) {  // cos: sum (-1)^n r^2n / (2n)!
    c = 1.0 - c * r2 / ((2.0 * n + 1.0) * (2.0 * n + 2.0));
  }
  switch (((k % 4) + 4) % 4) {
    case 0:
      return {s, c};
    case 1:
      return {c, -s};
    case 2:
      return {-s, -c};
    default:
      return {-c, s};
  }
}

inline double degreesToRadians(double degrees) {
  return degrees * (kPi / 180.0);
}

// atan2(y, x) in (-pi, pi] from + - * / and sqrt: |y/x| or its reciprocal
// brought into [0, 1], the angle halved three times by
// atan(t) = 2 atan(t / (1 + sqrt(1 + t^2))) (t <= tan(pi/32) ~ 0.0985),
// then the Taylor series to t^31 (below 1 ulp of a double there).
// atan2(0, 0) = 0; atan2(+0, x < 0) = pi.
inline double deterministicAtan2(double y, double x) {
  const double ax = x < 0.0 ? -x : x, ay = y < 0.0 ? -y : y;
  if (ax == 0.0 && ay == 0.0) return 0.0;
  const bool swap = ay > ax;
  double t = swap ? ax / ay : ay / ax;  // in [0, 1]
  for (int i = 0; i < 3; ++i)
    t = t / (1.0 + std::sqrt(1.0 + t * t));
  const double t2 = t * t;
  double s = 0.0;
  for (int n = 15; n >= 0; --n)
    s = 1.0 / (2.0 * n + 1.0) - t2 * s;
  double a = 8.0 * t * s;  // atan(min / max) in [0, pi/4]
  if (swap) a = kPi / 2.0 - a;
  if (x < 0.0) a = kPi - a;
  return y < 0.0 ? -a : a;
}

}  // namespace pipeline
