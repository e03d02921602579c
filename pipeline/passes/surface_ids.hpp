// Which surface each pixel shows: after the depth prepass, one pass with
// depth EQUAL into two R32_UINT targets, the object (its index + 1, 0 = no
// surface) and the triangle (the fragment input's primitive, GL's
// gl_PrimitiveID). The reference measures V at these surfaces and the exact
// twins evaluate their algorithms there; exactSurfacePoint gives the pixel
// centre's point on its triangle in double, free of the depth buffer's
// quantisation.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/frame/scene_geometry.hpp"
#include "pipeline/scene/scene.hpp"
#include "raster/device.hpp"

namespace pipeline {

struct SurfaceIds {
  int width = 0, height = 0;
  std::vector<int32_t> object;    // index into scene.objects, -1 = no surface
  std::vector<int32_t> triangle;  // index into that object's mesh.triangles, -1 = none
};

// `depth_fb` holds the prepass depth of `geometry` (its depth test EQUAL
// keeps exactly the fragments that won the prepass).
SurfaceIds surfaceIds(raster::Device& device, const raster::Framebuffer& depth_fb,
                      const SceneGeometry& geometry);

// Where the ray through pixel (x, y)'s centre meets the plane of triangle
// (a, b, c), in double; `inverse_vp` the inverse view-projection. The
// unprojected depth-range midpoint when the ray is parallel to the plane.
glm::dvec3 exactSurfacePoint(const Mat4& inverse_vp, int width, int height, int x, int y,
                             const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// The exact surface point of pixel (x, y) when it shows a receiving object.
std::optional<glm::dvec3> exactReceiverPoint(const Scene& scene, const SurfaceIds& ids,
                                             const Mat4& inverse_vp, int x, int y);

}  // namespace pipeline
