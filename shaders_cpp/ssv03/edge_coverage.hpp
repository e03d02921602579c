// How much of an area light lies beyond one silhouette edge as seen from a
// shaded point p: the per-edge term of the optimized soft shadow volume
// algorithm (Assarsson et al. 2003, section 4.2). The edge is clipped to the
// light as p sees it and projected onto the light's plane (p0, p1, in
// coordinates where the light centre is the origin); the term is the part of
// the light between the rays from the centre through p0 and p1 (the minor
// sector) minus the triangle (centre, p0, p1), as a fraction of the light's
// area, in [0, 1/2]. Summed over a silhouette with the sign of the edge's
// side (the wedge half), it turns the hard shadow from the centre into the
// visible fraction (precision.md section 22).
//   Sphere: the disk of radius r facing p (the light seen from p); light
//   space has p at the origin, the centre at z = 1 and the radius 1, where
//   the light's cone is x^2 + y^2 = z^2; the edge is clipped to the cone's
//   upper nappe (a quadratic) and to z <= 1, then divided by z.
//   Rect: homogeneous coordinates (X, Y, W) with W the distance along the
//   light's normal in units of p's distance to its plane, so the light is
//   |X| <= W, |Y| <= W once X, Y are scaled by the half extents; the edge is
//   clipped to those four planes and W <= 1 (Liang-Barsky), then divided by W.
//   The z <= 1 and W <= 1 clips are ours: the paper rejects only points
//   behind p, but an edge part beyond the light's plane hides none of it.
// Templated on the scalar: float is what the fragment programs run, double
// the tests' yardstick. The minor sector's area needs an angle: `Atan2` is
// a callable (shaders::atan2Approx in float, deterministicAtan2 in double).
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace shaders {

template <class T>
struct ProjectedEdge {
  bool visible = false;         // some of the edge is in front of the light
  glm::vec<2, T> p0{0}, p1{0};  // light-plane coordinates, the light being the unit disk / square
};

// An orthonormal frame (t, b) perpendicular to unit n, without branches on
// near-equal values (Duff et al. 2017).
template <class T>
void perpendicularFrame(const glm::vec<3, T>& n, glm::vec<3, T>& t, glm::vec<3, T>& b) {
  const T sign = n.z >= T(0) ? T(1) : T(-1);
  const T a = T(-1) / (sign + n.z);
  const T c = n.x * n.y * a;
  t = glm::vec<3, T>(T(1) + sign * n.x * n.x * a, sign * c, -sign * n.x);
  b = glm::vec<3, T>(c, sign + n.y * n.y * a, -n.y);
}

// The sphere light (centre c, radius r) as the disk facing p; the edge
// (e0, e1) clipped to its cone from p and projected to the unit disk.
template <class T>
ProjectedEdge<T> projectToSphereLight(const glm::vec<3, T>& p, const glm::vec<3, T>& c, T r,
                                      const glm::vec<3, T>& e0, const glm::vec<3, T>& e1) {
  using V3 = glm::vec<3, T>;
  ProjectedEdge<T> out;
  const V3 w = c - p;
  const T dist = std::sqrt(glm::dot(w, w));
  if (!(dist > r)) return out;  // p inside the light: no cone
  const V3 ez = w / dist;
  V3 ex, ey;
  perpendicularFrame(ez, ex, ey);
  const T inv_r = T(1) / r, inv_d = T(1) / dist;
  auto toLight = [&](const V3& e) {
    const V3 rel = e - p;
    return V3(glm::dot(rel, ex) * inv_r, glm::dot(rel, ey) * inv_r, glm::dot(rel, ez) * inv_d);
  };
  const V3 a = toLight(e0);
  const V3 d = toLight(e1) - a;
  T lo = 0, hi = 1;
  // Between p and the light: 0 <= z <= 1 (the paper rejects z < 0 only; a
  // part beyond the light's plane hides nothing of it) ...
  if (d.z > T(0)) {
    lo = std::max(lo, -a.z / d.z);
    hi = std::min(hi, (T(1) - a.z) / d.z);
  } else if (d.z < T(0)) {
    hi = std::min(hi, -a.z / d.z);
    lo = std::max(lo, (T(1) - a.z) / d.z);
  } else if (a.z < T(0) || a.z > T(1)) {
    return out;
  }
  if (!(lo < hi)) return out;
  // ... and on the upper nappe: f(t) = x^2 + y^2 - z^2 = A t^2 + 2 B t + C <= 0; on the nappe
  // (convex) that is one interval of the segment.
  const T qa = d.x * d.x + d.y * d.y - d.z * d.z;
  const T qb = a.x * d.x + a.y * d.y - a.z * d.z;
  const T qc = a.x * a.x + a.y * a.y - a.z * a.z;
  if (qa == T(0)) {
    if (qb > T(0)) {
      hi = std::min(hi, -qc / (T(2) * qb));
    } else if (qb < T(0)) {
      lo = std::max(lo, -qc / (T(2) * qb));
    } else if (qc > T(0)) {
      return out;
    }
  } else {
    const T disc = qb * qb - qa * qc;
    if (disc < T(0)) {
      if (qa > T(0)) return out;  // f > 0 everywhere; else f < 0 everywhere
    } else {
      // The stable pair of roots: q = -(B + sign(B) sqrt(disc)), q / A and C / q.
      const T sq = std::sqrt(disc);
      const T q = qb >= T(0) ? -(qb + sq) : -(qb - sq);
      T r1 = q != T(0) ? q / qa : T(0);
      T r2 = q != T(0) ? qc / q : T(0);
      if (r1 > r2) std::swap(r1, r2);
      if (qa > T(0)) {
        lo = std::max(lo, r1);
        hi = std::min(hi, r2);
      } else {
        // f <= 0 outside [r1, r2]: the piece on the upper nappe is the one
        // left after the z clip; keep the longer if both survive rounding.
        const T lo1 = lo, hi1 = std::min(hi, r1);
        const T lo2 = std::max(lo, r2), hi2 = hi;
        if (hi1 - lo1 >= hi2 - lo2) {
          lo = lo1, hi = hi1;
        } else {
          lo = lo2, hi = hi2;
        }
      }
    }
  }
  if (!(lo < hi)) return out;
  const V3 c0 = a + lo * d, c1 = a + hi * d;
  if (!(c0.z > T(0)) || !(c1.z > T(0))) return out;  // p on the edge
  auto onDisk = [](glm::vec<2, T> q) {
    const T len2 = q.x * q.x + q.y * q.y;
    return len2 > T(1) ? q / std::sqrt(len2) : q;  // rounding past the rim
  };
  out.p0 = onDisk(glm::vec<2, T>(c0.x / c0.z, c0.y / c0.z));
  out.p1 = onDisk(glm::vec<2, T>(c1.x / c1.z, c1.y / c1.z));
  out.visible = true;
  return out;
}

// The rect light (centre c, half extents hu, hv along unit axes u, v) seen
// from p; the edge clipped to it and projected into the unit square.
template <class T>
ProjectedEdge<T> projectToRectLight(const glm::vec<3, T>& p, const glm::vec<3, T>& c,
                                    const glm::vec<3, T>& u, const glm::vec<3, T>& v, T hu, T hv,
                                    const glm::vec<3, T>& e0, const glm::vec<3, T>& e1) {
  using V3 = glm::vec<3, T>;
  ProjectedEdge<T> out;
  const V3 n = glm::cross(u, v);
  const V3 w = c - p;
  T s = glm::dot(w, n);
  if (s == T(0)) return out;  // p in the light's plane
  const T inv_s = T(1) / s;   // negative when p is on the light's back: W flips with it
  const T cu = glm::dot(w, u), cv = glm::dot(w, v);
  auto toClip = [&](const V3& e) {
    const V3 rel = e - p;
    const T wq = glm::dot(rel, n) * inv_s;
    return V3((glm::dot(rel, u) - wq * cu) / hu, (glm::dot(rel, v) - wq * cv) / hv, wq);
  };
  const V3 a = toClip(e0);
  const V3 d = toClip(e1) - a;
  T lo = 0, hi = 1;
  // X - W <= 0, -X - W <= 0, Y - W <= 0, -Y - W <= 0, and W <= 1 (between
  // p and the light's plane).
  const T g0[5] = {a.x - a.z, -a.x - a.z, a.y - a.z, -a.y - a.z, a.z - T(1)};
  const T dg[5] = {d.x - d.z, -d.x - d.z, d.y - d.z, -d.y - d.z, d.z};
  for (int k = 0; k < 5; ++k) {
    if (dg[k] > T(0)) {
      hi = std::min(hi, -g0[k] / dg[k]);
    } else if (dg[k] < T(0)) {
      lo = std::max(lo, -g0[k] / dg[k]);
    } else if (g0[k] > T(0)) {
      return out;
    }
  }
  if (!(lo < hi)) return out;
  const V3 c0 = a + lo * d, c1 = a + hi * d;
  if (!(c0.z > T(0)) || !(c1.z > T(0))) return out;
  auto inSquare = [](T x) { return std::clamp(x, T(-1), T(1)); };
  out.p0 = glm::vec<2, T>(inSquare(c0.x / c0.z), inSquare(c0.y / c0.z));
  out.p1 = glm::vec<2, T>(inSquare(c1.x / c1.z), inSquare(c1.y / c1.z));
  out.visible = true;
  return out;
}

template <class T>
T cross2(const glm::vec<2, T>& a, const glm::vec<2, T>& b) {
  return a.x * b.y - a.y * b.x;
}

// The disk's part beyond the chord p0 p1 within its minor sector, over the
// disk's area: (angle - |p0 x p1|) / (2 pi).
template <class T, class Atan2>
T diskBeyondFraction(const ProjectedEdge<T>& e, Atan2 atan2) {
  if (!e.visible) return T(0);
  const T cr = std::fabs(cross2(e.p0, e.p1));
  const T angle = atan2(cr, glm::dot(e.p0, e.p1));
  const T f = (angle - cr) / T(2 * 3.14159265358979323846);
  return std::clamp(f, T(0), T(0.5));
}

// The unit square's boundary between the rays from the origin through a and
// b (the minor sector, counter-clockwise from a to b when a x b >= 0): the
// rays' exits and the corners strictly inside the sector, in
// counter-clockwise order; 0 points when an end is the origin. Swaps a and
// b into that order.
template <class T>
int squareSectorBoundary(glm::vec<2, T>& a, glm::vec<2, T>& b, glm::vec<2, T> (&out)[4]) {
  using V2 = glm::vec<2, T>;
  if (cross2(a, b) < T(0)) std::swap(a, b);
  auto exit = [](const V2& q) {
    const T m = std::max(std::fabs(q.x), std::fabs(q.y));
    return m > T(0) ? q / m : q;
  };
  const V2 b0 = exit(a), b1 = exit(b);
  if (b0 == V2(0) || b1 == V2(0)) return 0;
  const V2 corners[4] = {V2(1, 1), V2(-1, 1), V2(-1, -1), V2(1, -1)};
  int n = 0;
  out[n++] = b0;
  for (const V2& k : corners) {
    if (n < 3 && cross2(b0, k) > T(0) && cross2(k, b1) > T(0)) out[n++] = k;
  }
  if (n == 3 && cross2(out[1], out[2]) < T(0)) std::swap(out[1], out[2]);
  out[n++] = b1;
  return n;
}

// The unit square's area in the minor sector between the rays from the
// origin through a and b, over the square's area 4: exact polygon
// arithmetic (shoelace from the origin over the sector's boundary).
template <class T>
T squareSectorFraction(glm::vec<2, T> a, glm::vec<2, T> b) {
  glm::vec<2, T> boundary[4];
  const int n = squareSectorBoundary(a, b, boundary);
  T twice = T(0);
  for (int i = 0; i + 1 < n; ++i)
    twice += cross2(boundary[i], boundary[i + 1]);
  return std::clamp(twice / T(8), T(0), T(0.5));
}

// The square's part beyond the segment within its minor sector, over its area.
template <class T>
T squareBeyondFraction(const ProjectedEdge<T>& e) {
  if (!e.visible) return T(0);
  const T f = squareSectorFraction(e.p0, e.p1) - std::fabs(cross2(e.p0, e.p1)) / T(8);
  return std::clamp(f, T(0), T(0.5));
}

}  // namespace shaders
