// Deterministic replacements for the libm functions the pipeline needs
// (DESIGN.md rule 2): built from +, -, *, / and sqrt only, which IEEE rounds
// correctly, so every machine and libc computes the same last bit.
#pragma once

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

}  // namespace pipeline
