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
