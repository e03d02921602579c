// Sample sets on the area lights, shared by the Embree reference and by the
// techniques that sample the light (accum, and later dcs08), so that "same
// samples" comparisons are possible: N points of the unit square, stratified
// on a sqrt(N) x sqrt(N) grid (N a perfect square) with one jittered point per
// cell from a fixed seed, mapped to the light:
//   sphere: the disk of the light's radius centred at its centre and
//     perpendicular to P - centre (the definition the seed papers use),
//     through Shirley and Chiu's concentric map (area-preserving);
//   rect: centre + (2u - 1) half_u + (2v - 1) half_v.
// All in double with deterministic_math.hpp, so the points are the same on
// every machine.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/scene/scene.hpp"

namespace pipeline {

// Throws InputError unless n is a perfect square in [1, 65536]. Without
// jitter every sample is its cell's centre (N = 1: the light's centre).
std::vector<glm::dvec2> stratifiedSamples(int n, uint64_t seed, bool jitter = true);
// The same for any n in [1, 65536]: a rows x cols grid, rows the largest
// divisor of n not above sqrt(n) (128: 8 x 16), filled row by row from the
// same stream, so a perfect square gives stratifiedSamples' points.
std::vector<glm::dvec2> stratifiedGrid(int n, uint64_t seed, bool jitter = true);

// The point of the light for unit sample u, as seen from p (p matters for
// spheres only: the disk faces p).
glm::dvec3 lightSamplePoint(const Light& light, const glm::dvec3& p, const glm::dvec2& u);

// The sphere case in its parts, so that a caller with many points and one
// sample set maps the samples to the disk once (the angles are the costly
// part) and builds one frame per point: lightSamplePoint is
// diskPoint(light, diskFrameFacing(light, p), concentricDisk(u)), bit for bit.
struct DiskSample {
  double r = 0.0, cos = 1.0, sin = 0.0;  // polar coordinates on the unit disk
};
DiskSample concentricDisk(const glm::dvec2& u);
struct DiskFrame {
  glm::dvec3 t{0.0}, b{0.0};  // orthonormal, perpendicular to p - centre
};
DiskFrame diskFrameFacing(const Light& light, const glm::dvec3& p);
glm::dvec3 diskPoint(const Light& light, const DiskFrame& frame, const DiskSample& d);

// The centre of the receiving objects' bounds (world, double): the point a
// fixed sample set's sphere disk faces.
glm::dvec3 receiversCentre(const Scene& scene);

// A fixed sample set: the same N world points for every receiver point. For
// a sphere the disk faces receiversCentre(scene) instead of each P (for a
// rect light the points never depend on P). This is the set accum draws its
// hard shadows from and the reference traces with fixed_samples, so the two
// can be compared sample for sample.
std::vector<glm::dvec3> fixedLightSamples(const Scene& scene, const Light& light,
                                          const std::vector<glm::dvec2>& unit);

// The sphere a technique written for spherical lights sees (wedge02,
// flood04): a sphere or disk is the sphere of its radius, a rect the sphere
// whose facing disk has the rect's area, r = sqrt(4 |half_u x half_v| / pi).
double sphereRadius(const Light& light);

// An orthonormal frame (t, b) perpendicular to unit vector n, chosen without
// branches on near-equal values (Duff et al. 2017).
void orthonormalFrame(const glm::dvec3& n, glm::dvec3& t, glm::dvec3& b);

}  // namespace pipeline
