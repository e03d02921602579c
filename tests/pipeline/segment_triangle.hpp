// The tests' brute-force visibility primitive: whether a segment meets a
// triangle (Möller-Trumbore in double), for counting light points hidden by
// an occluder.
#pragma once

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace testing_support {

inline bool segmentMeetsTriangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& p,
                                 const glm::dvec3& q, const glm::dvec3& r) {
  const glm::dvec3 d = b - a, e1 = q - p, e2 = r - p;
  const glm::dvec3 h = glm::cross(d, e2);
  const double det = glm::dot(e1, h);
  if (std::abs(det) < 1e-300) return false;
  const glm::dvec3 s = a - p;
  const double u = glm::dot(s, h) / det;
  const glm::dvec3 qv = glm::cross(s, e1);
  const double v = glm::dot(d, qv) / det;
  const double t = glm::dot(e2, qv) / det;
  return u >= 0 && v >= 0 && u + v <= 1 && t >= 0 && t <= 1;
}

}  // namespace testing_support
