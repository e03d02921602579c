// The wedges of the optimized soft shadow volume algorithm (Assarsson et al.
// 2003, section 4.1), built on the CPU in double. One wedge per silhouette
// edge as seen from the light centre c (silhouettes.hpp's signed counts; count
// k gives k wedges). Unlike the 2002 wedges these are independent bounding
// volumes: the fragment program's per-edge term is exact and vanishes
// outside the edge's penumbra, so a wedge only has to enclose that penumbra
// (the union over the edge's points x of the light reflected through x):
//   the edge end farther from c is first moved towards c to the other end's
//   distance, which makes the front and back surfaces planes (the moved
//   edge's penumbra encloses the true one: each true cone lies inside the
//   wider cone of the moved point on its ray from c);
//   sphere: front and back planes hold the moved edge and touch the sphere
//   (n = (r/h) w +- sqrt(1 - r^2/h^2) q, w towards c from the edge's line at
//   distance h, q the quad normal); each end v has the plane through v that
//   touches the sphere and leans out of the edge: n = cos(b) u - sin(b) a,
//   a = (v - c)/|v - c|, u the outward edge direction without its a part,
//   sin(b) = r/|v - c| (it bounds every cone of the edge while n . (edge
//   direction into the edge) <= 0; an end where that fails has no plane);
//   rect: front and back are the two planes through the moved edge and a
//   light corner that have all four corners on one side; each end's sides
//   are the faces of the light's pyramid reflected through v whose normals
//   lean out of the edge (the paper's "two outermost triangles", and any
//   other face that bounds the edge's pyramids);
//   an edge whose line meets the light (no such planes) keeps the whole
//   bounds: correct, as the paper notes, but costly; counted.
// The edge's shadow-volume quad plane splits the wedge into its inner half
// (inside the volume: the program's term is added) and outer half
// (subtracted); each half is the bounds clipped by the wedge's planes and
// the quad plane, closed and convex (the paper's centre polygons are the
// cap on the quad plane).
#pragma once

#include <array>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/geometry/convex_solid.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/mesh/mesh.hpp"

namespace pipeline {

struct SoftShadowLight {
  bool rect = false;
  glm::dvec3 center{0.0};
  double radius = 0.0;                        // sphere
  glm::dvec3 half_u{0.0}, half_v{0.0};        // rect
  std::array<glm::dvec3, 4> corners() const;  // rect, in order around it
};

struct SoftShadowWedge {
  glm::dvec3 e0{0.0}, e1{0.0};     // the silhouette edge, oriented as its volume quad
  WedgePlane quad;                 // through e0, e1 and c, n out of the volume
  std::vector<WedgePlane> planes;  // front, back and sides; n out of the wedge
  bool through_light = false;      // the edge's line meets the light: the bounds
  // [0] the inner half (quad distance <= 0), [1] the outer half; triangles
  // counter-clockwise seen from outside, 3 per triangle.
  std::array<std::vector<glm::dvec3>, 2> halves;
  std::array<bool, 2> eye_inside{false, false};  // the eye within (or on) the half
  // The half's planes: the wedge's and the quad's (flipped for the outer).
  std::vector<WedgePlane> halfPlanes(int half) const;
};

struct SoftShadowWedgeStats {
  size_t silhouette_edges = 0;  // distinct, before multiplicity
  size_t wedges = 0;
  size_t dropped_radial = 0;  // edges along the direction to c: no quad, no term
  size_t moved_ends = 0;      // far ends moved towards c
  size_t through_light = 0;
  size_t open_ends = 0;  // ends without a bounding side plane
  size_t triangles = 0;
};

struct SoftShadowWedgeOptions {
  // Rect lights: the tight wedges from the light's pyramids, or (false) the
  // sphere wedges of the sphere through its corners, to measure the paper's
  // claim that the tight ones rasterize fewer fragments.
  bool tight_rect = true;
};

// The wedges of the mesh's silhouette from the light centre ...
std::vector<SoftShadowWedge> buildSoftShadowWedges(const TriangleMesh& mesh,
                                                   const EdgeAdjacency& adjacency,
                                                   const SoftShadowLight& light,
                                                   const WedgeBounds& bounds, const glm::dvec3& eye,
                                                   const SoftShadowWedgeOptions& options,
                                                   SoftShadowWedgeStats* stats);
// ... or of the given silhouette edges (one loop of it, say).
std::vector<SoftShadowWedge> buildSoftShadowWedges(const TriangleMesh& mesh,
                                                   const std::vector<SilhouetteEdge>& edges,
                                                   const SoftShadowLight& light,
                                                   const WedgeBounds& bounds, const glm::dvec3& eye,
                                                   const SoftShadowWedgeOptions& options,
                                                   SoftShadowWedgeStats* stats);

// The silhouette split into its loops (the paper's section 5.1): edges that
// share a vertex belong to one loop (every silhouette vertex joins an even
// number of silhouette edges, so a component is a closed loop, or several
// loops through one vertex, which stay together). Loops in the order of
// their first edge; edges in their given order.
std::vector<std::vector<SilhouetteEdge>> silhouetteLoops(const std::vector<SilhouetteEdge>& edges);

}  // namespace pipeline
