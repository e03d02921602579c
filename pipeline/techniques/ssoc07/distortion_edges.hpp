// ssoc07's silhouettes on the CPU (Mo, Popescu & Wyman 2007, section 3.2.1,
// steps 1 and 3): the casters' silhouette edges from the light's centre with
// their normals from the geometry, each cube face's view of them (clipped to
// twice the face's field, NDC within [-2, 2], so a region reaching over the
// face's edge is still drawn), and the quads that extrude them along their
// image normals, as wide as the widest penumbra any receiver behind them
// could have (r (1/z_near - 1/far)), plus a guard; the programs trim each
// texel to its own z_far.
#pragma once

#include <memory>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/frame/scene_geometry.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/scene/camera.hpp"
#include "pipeline/scene/scene.hpp"
#include "raster/surface.hpp"
#include "shaders_cpp/ssoc07/ssoc_distortion.hpp"

namespace pipeline {

// A silhouette edge in world space, oriented as silhouetteEdges() orients it.
struct WorldEdge {
  glm::dvec3 from, to;
};
std::vector<WorldEdge> lightSilhouettes(const Scene& scene, const SceneGeometry& geometry,
                                        const glm::dvec3& light);

// The widest quad half-width (NDC): past it a penumbra spans more than the
// face twice over, and the face's view of it no longer means much.
inline constexpr double kMaxSsocReach = 4.0;

// One face's edges in double, and each one's quad half-width (NDC).
struct FaceEdges {
  std::vector<shaders::SsocEdge<double>> edges;
  std::vector<double> reach;
};
// With `oblique`, the reach allows for imageRadius's widening at the quad's
// corners. `far` bounds the depth behind any edge: faceFar()'s.
FaceEdges faceEdges(const std::vector<WorldEdge>& edges, const Mat4& view_projection,
                    const glm::dvec3& light, double radius, bool oblique, double near, double far);

// The farthest view depth face `face` of `maps` stores (its far plane if
// a texel is empty): no z_far there exceeds it, so no penumbra reaches past
// r (1/z_near - 1/faceFar), and the quads need be no wider.
double faceFar(const CubeShadowMaps& maps, int face);

// The quads of one map, 6 clip-space vertices an edge (triangles 2k, 2k + 1
// are edge k's), each extended by `guard` (NDC) past its edge and its reach.
std::vector<glm::vec4> distortionQuads(const FaceEdges& face, bool inner, double guard);

// The edges as the programs read them (RGBA32F, shaders_cpp/ssoc07/ssoc_programs.hpp).
std::unique_ptr<raster::ColorSurface> edgeTexture(const FaceEdges& face);

}  // namespace pipeline
