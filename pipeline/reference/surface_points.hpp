// The surface point of every pixel exactly as penumbra rasterizes it: the
// render driver's depth prepass (same geometry, same state, so the same
// depth bits), an id pass (depth EQUAL, two R32_UINT targets: the object and
// the triangle, gl_PrimitiveID), and each pixel's centre unprojected at its
// depth in double. The reference (reference.hpp)
// measures V at these points, so its error against a technique is the
// shadowing error alone, not a rasterization difference.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/scene/scene.hpp"

namespace pipeline {

struct SurfacePoints {
  int width = 0, height = 0;
  std::vector<glm::dvec3> position;  // valid where object >= 0
  std::vector<int32_t> object;       // index into scene.objects, -1 = no surface
  std::vector<int32_t> triangle;     // index into that object's mesh.triangles
  std::vector<uint32_t> depth_keys;  // the prepass depth (D24 keys)
};

SurfacePoints surfacePoints(const Scene& scene, int width, int height, int threads = 0);

}  // namespace pipeline
