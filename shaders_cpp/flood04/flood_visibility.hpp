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
#include <utility>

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

// The boundary test (the paper's Laplacian, -1 around +8, of the lit image
// is negative at an unlit pixel exactly when a neighbour is lit): whether
// one of pixel (x, y)'s 8 neighbours is lit; lit(u, v) says so for any
// pixel, false off the image. One rule for the program, the readback's
// counts and the twin.
template <class Lit>
bool hasLitNeighbour(int x, int y, const Lit& lit) {
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      if ((dx != 0 || dy != 0) && lit(x + dx, y + dy)) return true;
  return false;
}

// The map's silhouette rule: a covered texel (i, j) of a size x size face
// is a silhouette texel when one of its 8 neighbours in the face is
// uncovered or lies farther from the light than (1 + gap) times its own
// distance (compared squared). texel(u, v) gives (covered, q - Lc).
template <class T, class Texel>
bool silhouetteTexel(int i, int j, int size, T gap, const Texel& texel) {
  const auto [covered, q] = texel(i, j);
  if (!covered) return false;
  const T limit = glm::dot(q, q) * ((T(1) + gap) * (T(1) + gap));
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int u = i + dx, v = j + dy;
      if ((dx == 0 && dy == 0) || u < 0 || v < 0 || u >= size || v >= size) continue;
      const auto [n_covered, nq] = texel(u, v);
      if (!n_covered || glm::dot(nq, nq) > limit) return true;
    }
  }
  return false;
}

// V of a pixel through one occluder point from the cap: inner pixels see
// the cap, outer pixels lose it.
template <class T>
T floodVisibility(T cap, bool inner) {
  return inner ? cap : T(1) - cap;
}

}  // namespace shaders
