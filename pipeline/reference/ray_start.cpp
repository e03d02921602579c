#include "pipeline/reference/ray_start.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace pipeline {
namespace {

double largestMagnitude(const glm::dvec3& v) {
  return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

// Round to float, then one step further along `away` where rounding went the
// other way, so the origin never lands nearer the plane than `value`.
float roundAway(double value, double away) {
  float f = static_cast<float>(value);
  if (away > 0.0 && static_cast<double>(f) < value)
    f = std::nextafter(f, std::numeric_limits<float>::infinity());
  if (away < 0.0 && static_cast<double>(f) > value)
    f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

RayStart rayStart(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::dvec3& p) {
  const glm::dvec3 da(a), db(b), dc(c);
  const glm::dvec3 n = glm::cross(db - da, dc - da);
  const double len = glm::length(n);
  RayStart s;
  s.point = p;
  const double scale = std::max(
      {largestMagnitude(p), largestMagnitude(da), largestMagnitude(db), largestMagnitude(dc)});
  s.offset = kRayStartOffsetScale * scale;
  if (len == 0.0) return s;  // no plane (never rasterized, never hit): the point as given
  s.normal = n / len;
  s.point = p - glm::dot(s.normal, p - da) * s.normal;
  return s;
}

glm::vec3 rayOrigin(const RayStart& start, const glm::dvec3& q) {
  const double side = glm::dot(start.normal, q - start.point) >= 0.0 ? 1.0 : -1.0;
  const glm::dvec3 push = side * start.offset * start.normal;
  const glm::dvec3 o = start.point + push;
  return {roundAway(o.x, push.x), roundAway(o.y, push.y), roundAway(o.z, push.z)};
}

}  // namespace pipeline
