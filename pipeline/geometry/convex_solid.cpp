#include "pipeline/geometry/convex_solid.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace pipeline {
namespace {

// Monotonic in the angle of (x, y), without a transcendental.
double pseudoAngle(double x, double y) {
  const double s = std::abs(x) + std::abs(y);
  if (s == 0.0) return 0.0;
  const double t = y / s;  // in [-1, 1]
  return x >= 0.0 ? (y >= 0.0 ? t : 4.0 + t) : 2.0 - t;
}

}  // namespace

WedgePlane planeThrough(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  WedgePlane p;
  p.n = glm::normalize(glm::cross(b - a, c - a));
  p.d = -glm::dot(p.n, a);
  return p;
}

WedgePlane planeWithNormal(const glm::dvec3& n, const glm::dvec3& through) {
  WedgePlane p;
  p.n = glm::normalize(n);
  p.d = -glm::dot(p.n, through);
  return p;
}

// Flips the plane so that `inside` has a negative distance.
WedgePlane orientedAway(WedgePlane p, const glm::dvec3& inside) {
  if (p.distance(inside) > 0.0) {
    p.n = -p.n;
    p.d = -p.d;
  }
  return p;
}

// A direction in the plane: v without its component along the normal.
glm::dvec3 inPlane(const glm::dvec3& v, const glm::dvec3& n) {
  return glm::normalize(v - glm::dot(v, n) * n);
}

// The solid's faces clipped to the half-space distance <= 0; the cut is
// closed with a cap face. An edge's intersection is computed from its
// lexicographically smaller end, so the two faces sharing it get the same
// point and the solid stays watertight.
std::vector<Polygon> clipSolid(const std::vector<Polygon>& faces, const WedgePlane& plane) {
  std::vector<Polygon> out;
  std::vector<glm::dvec3> cut;
  auto less = [](const glm::dvec3& a, const glm::dvec3& b) {
    return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
  };
  for (const Polygon& face : faces) {
    Polygon kept;
    const size_t n = face.size();
    for (size_t i = 0; i < n; ++i) {
      const glm::dvec3& a = face[i];
      const glm::dvec3& b = face[(i + 1) % n];
      const double da = plane.distance(a), db = plane.distance(b);
      if (da <= 0.0) kept.push_back(a);
      if (da == 0.0) cut.push_back(a);
      if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) {
        const bool a_first = less(a, b);
        const glm::dvec3& p = a_first ? a : b;
        const glm::dvec3& q = a_first ? b : a;
        const double dp = a_first ? da : db, dq = a_first ? db : da;
        const glm::dvec3 x = p + (dp / (dp - dq)) * (q - p);
        kept.push_back(x);
        cut.push_back(x);
      }
    }
    if (kept.size() >= 3) out.push_back(std::move(kept));
  }
  std::sort(cut.begin(), cut.end(), less);
  cut.erase(std::unique(cut.begin(), cut.end()), cut.end());
  if (cut.size() >= 3) {
    glm::dvec3 centre(0.0);
    for (const glm::dvec3& p : cut)
      centre += p;
    centre /= static_cast<double>(cut.size());
    const glm::dvec3 u =
        inPlane(std::abs(plane.n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0), plane.n);
    const glm::dvec3 v = glm::cross(plane.n, u);  // u x v = n: counter-clockwise seen from outside
    std::sort(cut.begin(), cut.end(), [&](const glm::dvec3& a, const glm::dvec3& b) {
      return pseudoAngle(glm::dot(a - centre, u), glm::dot(a - centre, v)) <
             pseudoAngle(glm::dot(b - centre, u), glm::dot(b - centre, v));
    });
    out.push_back(std::move(cut));
  }
  return out;
}

std::vector<Polygon> boxFaces(const WedgeBounds& b) {
  const glm::dvec3 l = b.lo, h = b.hi;
  auto p = [&](int x, int y, int z) {
    return glm::dvec3(x ? h.x : l.x, y ? h.y : l.y, z ? h.z : l.z);
  };
  return {
      {p(0, 0, 0), p(0, 0, 1), p(0, 1, 1), p(0, 1, 0)},  // -x
      {p(1, 0, 0), p(1, 1, 0), p(1, 1, 1), p(1, 0, 1)},  // +x
      {p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1)},  // -y
      {p(0, 1, 0), p(0, 1, 1), p(1, 1, 1), p(1, 1, 0)},  // +y
      {p(0, 0, 0), p(0, 1, 0), p(1, 1, 0), p(1, 0, 0)},  // -z
      {p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1)},  // +z
  };
}

void triangulate(const std::vector<Polygon>& faces, std::vector<glm::dvec3>& out) {
  for (const Polygon& f : faces) {
    for (size_t k = 1; k + 1 < f.size(); ++k)
      out.insert(out.end(), {f[0], f[k], f[k + 1]});
  }
}

}  // namespace pipeline
