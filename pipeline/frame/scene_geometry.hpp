// A scene's geometry for one frame: every object in clip space (world
// positions through the camera in double, rounded once to float), the
// vertices of the shading pass, and each caster's edge adjacency, built once.
// Shading vertices are per triangle corner, with the smooth normal of the
// welded vertex unless it bends more than 40 degrees from the face normal
// (box edges and cylinder rims stay sharp); they carry the same clip
// positions as the indexed prepass mesh, so depth EQUAL matches exactly.
#pragma once

#include <string>
#include <vector>

#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/scene/camera.hpp"
#include "pipeline/scene/scene.hpp"
#include "raster/device.hpp"
#include "shaders_cpp/lighting.hpp"

namespace pipeline {

struct ObjectGeometry {
  std::string name;                         // the scene object's (pixel traces)
  std::vector<glm::vec4> clip;              // per vertex
  std::vector<uint32_t> indices;            // triangle list
  std::vector<shaders::LitVertex> corners;  // 3 per triangle, in triangle order
  EdgeAdjacency adjacency;                  // casters only
};

struct SceneGeometry {
  int width = 0, height = 0;
  Mat4 view_projection{};
  std::vector<ObjectGeometry> objects;  // as scene.objects
  glm::vec4 toClip(const glm::vec3& world) const { return transformToClip(view_projection, world); }
};

SceneGeometry buildSceneGeometry(const Scene& scene, int width, int height);
// The same objects seen through another view-projection (flood04's enlarged
// frustum: the camera's, widened by a margin of pixels).
SceneGeometry buildSceneGeometry(const Scene& scene, int width, int height,
                                 const Mat4& view_projection);

// The depth prepass (SCENE.md pass A, colour writes off): every object, in
// scene order, into fb's depth. The render driver and surfacePoints() both
// draw it with this one function, so their depth bits are the same by
// construction (Render.PrepassDepthIsTheReferencesSurfaceDepth). Inside a
// batch when the device has one open.
void drawDepthPrepass(raster::Device& device, const raster::Framebuffer& fb,
                      const SceneGeometry& geometry);

}  // namespace pipeline
