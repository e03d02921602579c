// The bunny_plane scene of shared/data/SCENE.md, built exactly as that page
// defines it: normalised bunny on the 10x10 ground, gluLookAt/gluPerspective
// camera, light centre Lc, and the z-pass shadow-volume quads of its
// silhouette. Everything is transformed to clip space on the CPU in double and
// rounded once to float, so raster and a peer (llvmpipe) are fed identical
// clip-space vertices. The llvmpipe cross-checks and the bench use it as a
// fixed reference; data/scenes/default.json is the same scene as a scene file
// (Scene.DefaultIsSceneMdBunnyPlaneToTheBit).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/mesh/mesh.hpp"
#include "pipeline/scene/camera.hpp"
#include "raster/state.hpp"

namespace pipeline {

struct ClipMesh {
  std::vector<glm::vec4> clip;    // clip-space positions
  std::vector<glm::vec4> color;   // per-vertex lit colour (demo shading)
  std::vector<uint32_t> indices;  // triangle list
};

struct BunnyPlaneScene {
  int width = 512, height = 512;
  glm::dvec3 light_center{1.5, 3.0, 1.0};
  double light_radius = 0.3;
  TriangleMesh bunny_world;  // normalised, world space
  TriangleMesh ground_world;
  ClipMesh bunny, ground;  // prepass geometry
  ClipMesh shadow_quads;   // z-pass volume sides, two triangles per silhouette edge
  size_t silhouette_edges = 0;
};

// SCENE.md pass A (depth prepass: LESS, writes on) and pass B (z-pass
// volumes: LESS, writes off, two-sided stencil INCR_WRAP front / DECR_WRAP
// back). Colour writes stay on unless color_writes is false.
raster::PipelineState depthPrepassState(bool color_writes);
raster::PipelineState zpassShadowVolumeState(bool color_writes);

BunnyPlaneScene makeBunnyPlane(int width = 512, int height = 512);

}  // namespace pipeline
