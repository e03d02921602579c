// Transcendentals as a shader compiler expands them into float arithmetic
// (no libm call: DESIGN.md rule 2), for fragment programs that need an
// angle. The constants and the evaluation order are fixed, so every machine
// gets the same bits; the error against the exact function is pinned in
// tests/shaders (precision.md section 22).
#pragma once

namespace shaders {

// atan2(y, x) in [-pi, pi]: t = min(|x|, |y|) / max(|x|, |y|) in [0, 1], an
// odd degree-11 minimax polynomial for atan(t) on [0, 1] by Horner's rule,
// then the octant folded back. atan2(0, 0) = 0.
inline float atan2Approx(float y, float x) {
  const float ax = x < 0.0f ? -x : x, ay = y < 0.0f ? -y : y;
  const float mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  if (mx == 0.0f) return 0.0f;
  const float t = mn / mx, t2 = t * t;
  float p = -0.0117212f;
  p = p * t2 + 0.05265332f;
  p = p * t2 - 0.11643287f;
  p = p * t2 + 0.19354346f;
  p = p * t2 - 0.33262347f;
  p = p * t2 + 0.99997726f;
  p = p * t;
  if (ay > ax) p = 1.57079637f - p;
  if (x < 0.0f) p = 3.14159274f - p;
  return y < 0.0f ? -p : p;
}

}  // namespace shaders
