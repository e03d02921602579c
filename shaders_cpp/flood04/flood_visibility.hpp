// flood04's visibility of a spherical light from one pixel through one
// occluder point (Arvo, Hirvikorpi & Tyystjärvi 2004, section 3.1.2): the
// line from the receiver point P through the occluder point Q meets the
// plane through the light's centre facing P at X; the light's disk (radius
// r) is cut by the chord through X perpendicular to the centre -> X
// direction. The cap beyond the chord, over the disk's area, is what the
// occluder hides from an outer (lit) pixel and what an inner (umbra) pixel
// still sees: V = 1 - cap (outer), V = cap (inner). When X lies on or past
// the disk's rim the line misses the light, and the flood stops there.
// Templated on the scalar: float in the programs, double in the twin. The
// coordinates are relative to the light's centre (the paper's light-space
// coordinates).
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace shaders {

// The cap of the unit disk beyond a chord at distance u from its centre,
// over the disk's area: (acos u - u sqrt(1 - u^2)) / pi for u in [0, 1],
// with acos u = atan2(sqrt(1 - u^2), u) (the program's atan2, no libm),
// clamped to [0, 1/2]; 0 for u >= 1.
template <class T, class Atan2>
T capFraction(T u, Atan2 atan2) {
  if (!(u < T(1))) return T(0);
  const T a = std::max(u, T(0));
  const T s = std::sqrt(T(1) - a * a);
  const T cap = (atan2(s, a) - a * s) / T(3.14159265358979323846);
  return std::clamp(cap, T(0), T(0.5));
}

template <class T>
struct FloodLine {
  bool meets = false;      // X strictly inside the light's disk
  glm::vec<3, T> x{T(0)};  // X, relative to the light's centre
  T u = T(0);              // |X| / r
};

// The line from p through q (both relative to the light's centre) against
// the plane through the centre with normal p: X = p + t (q - p) with
// t = p.p / (p.p - p.q). A line that runs parallel to the plane or away
// from it (p.p - p.q <= 0) misses.
template <class T>
FloodLine<T> floodLine(const glm::vec<3, T>& p, const glm::vec<3, T>& q, T radius) {
  FloodLine<T> line;
  const T pp = glm::dot(p, p);
  const T den = pp - glm::dot(p, q);
  if (!(den > T(0)) || !(radius > T(0))) return line;
  const T t = pp / den;
  line.x = p + (q - p) * t;
  line.u = glm::length(line.x) / radius;
  line.meets = line.u < T(1);
  return line;
}

// X in the plane's own frame, in units of the radius: (X.t, X.b) / r with
// (t, b) Duff et al.'s orthonormal frame of the unit normal p / |p| (the
// frame the coverage table is indexed in; the table is symmetric, so any
// frame gives the same exact value, and this one fixes the rounding).
template <class T>
glm::vec<2, T> planeCoordinates(const glm::vec<3, T>& p, const glm::vec<3, T>& x, T radius) {
  const glm::vec<3, T> n = p / glm::length(p);
  const T sign = n.z >= T(0) ? T(1) : T(-1);
  const T a = T(-1) / (sign + n.z);
  const T b = n.x * n.y * a;
  const glm::vec<3, T> tv(T(1) + sign * n.x * n.x * a, sign * b, -sign * n.x);
  const glm::vec<3, T> bv(b, sign + n.y * n.y * a, -n.y);
  return glm::vec<2, T>(glm::dot(x, tv), glm::dot(x, bv)) / radius;
}

// V of a pixel through one occluder point from the cap: inner pixels see
// the cap, outer pixels lose it.
template <class T>
T floodVisibility(T cap, bool inner) {
  return inner ? cap : T(1) - cap;
}

}  // namespace shaders
