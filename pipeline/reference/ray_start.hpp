// Where a shadow ray leaves a surface point: the point moved onto its
// triangle's plane (in double) and then off it, along the geometric normal,
// by a bound on the error of the float origin and of Embree's triangle test,
// to the side the ray leaves by, with the float origin rounded away from the
// surface (pbrt-v4's OffsetRayOrigin, with our own bound). A ray that starts
// there cannot hit its own triangle, and at a convex edge cannot hit the
// neighbour either: the self-shadowing acne of a start a hair under the
// surface (a D24 depth is ~1e-5 off at 3.5 units) is gone, while a ray into
// a closed caster still finds the caster's far side.
#pragma once

#include <glm/vec3.hpp>

namespace pipeline {

struct RayStart {
  glm::dvec3 point{0.0};   // on the triangle's plane
  glm::dvec3 normal{0.0};  // unit geometric normal; zero for a degenerate triangle
  double offset = 0.0;     // how far off the plane the origin goes
};

// The largest coordinate magnitude of p and the triangle times this: the
// float origin's rounding (2^-24 relative) and the robust triangle test's
// error (tens of ulps of its operands) with margin (precision.md §20).
inline constexpr double kRayStartOffsetScale = 0x1p-18;

RayStart rayStart(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::dvec3& p);

// The float origin of a ray from `start` toward q: offset to q's side of the
// plane (the front side when q lies on it), each component rounded away from
// the plane.
glm::vec3 rayOrigin(const RayStart& start, const glm::dvec3& q);

}  // namespace pipeline
