// dcs08's light samples, shared with the reference so that it can trace
// exactly the points a pixel of dcs08 counts: a base pattern of N points
// (stratifiedGrid, in the light's unit coordinates: the square [-1, 1]^2 of
// a rect light's half extents, or the unit disk of a sphere light's radius
// through the concentric map), rounded as the sample texture holds them
// (float, or one byte a coordinate), and a tile of 2x2 orthogonal matrices
// that decorrelates neighbouring pixels: the program multiplies the
// projected edge by pixel (x, y)'s M (entry (x mod tile, y mod tile)), so
// the pixel sees the points M^T p. For disks M is a rotation by a random
// angle; for squares one of the square's eight symmetries (a rotation would
// carry points off the light).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/scene/scene.hpp"

namespace pipeline {

struct SamplePattern {
  bool disk = false;
  bool byte_positions = false;
  std::vector<glm::vec2> points;      // unit coordinates, as the program reads them
  int tile = 0;                       // 0: no decorrelation
  std::vector<glm::vec4> transforms;  // (m00, m01, m10, m11), row y * tile + x
  // Sample s of pixel (x, y) in unit coordinates, in double: M^T p.
  glm::dvec2 pointAt(int s, int x, int y) const;
  int size() const { return static_cast<int>(points.size()); }
};

// n in [1, 128]; tile 0 for none.
SamplePattern samplePattern(LightType type, int n, uint64_t seed, bool byte_positions, int tile);

// The world point of unit coordinates q on the light as seen from p (a
// sphere's disk faces p: light_samples.hpp's diskFrameFacing).
glm::dvec3 patternWorldPoint(const Light& light, const glm::dvec3& p, const glm::dvec2& q);

}  // namespace pipeline
