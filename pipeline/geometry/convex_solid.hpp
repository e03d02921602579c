// Convex solids as face lists, cut by planes on the CPU in double: the box
// of the scene clipped by a wedge's half-spaces (penumbra_wedges.hpp, ssv_wedges.hpp).
// Cuts are watertight: a cut point is computed from the edge's
// lexicographically smaller end, so both faces sharing an edge get the same
// point, and the cut is closed with a cap sorted without transcendentals.
#pragma once

#include <vector>

#include <glm/vec3.hpp>

namespace pipeline {

// A plane n.x + d = 0, n unit; the solid keeps distance <= 0.
struct WedgePlane {
  glm::dvec3 n{0.0};
  double d = 0.0;
  double distance(const glm::dvec3& p) const { return n.x * p.x + n.y * p.y + n.z * p.z + d; }
  WedgePlane flipped() const { return {-n, -d}; }
};

struct WedgeBounds {
  glm::dvec3 lo{0.0}, hi{0.0};
};

using Polygon = std::vector<glm::dvec3>;

WedgePlane planeThrough(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);
WedgePlane planeWithNormal(const glm::dvec3& n, const glm::dvec3& through);
// The plane flipped, if needed, so that `inside` has a distance <= 0.
WedgePlane orientedAway(WedgePlane p, const glm::dvec3& inside);
// v without its component along unit n, normalised.
glm::dvec3 inPlane(const glm::dvec3& v, const glm::dvec3& n);

// The six faces of the box, counter-clockwise seen from outside.
std::vector<Polygon> boxFaces(const WedgeBounds& b);
// The solid cut to the half-space distance <= 0, the cut closed by a cap.
std::vector<Polygon> clipSolid(const std::vector<Polygon>& faces, const WedgePlane& plane);
// The faces fanned into triangles (3 points each), appended to `out`.
void triangulate(const std::vector<Polygon>& faces, std::vector<glm::dvec3>& out);

}  // namespace pipeline
