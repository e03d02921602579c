// Geometry the shadow techniques share, computed on the CPU in double:
// edge adjacency (built once per mesh, vertices welded by position), which
// triangles face a point, the silhouette edges with respect to a point, and
// shadow-volume side quads extruded from it. Open boundaries and
// non-manifold edges are handled the robust way (Everitt & Kilgard 2002;
// Forest et al. 2008): each light-facing triangle on an edge contributes its
// own signed count, +1 traversing it a->b and -1 b->a, and an edge with net
// count k becomes |k| quads; a closed manifold mesh gives k in {-1, 0, 1}.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/mesh/mesh.hpp"
#include "pipeline/scene/scene.hpp"

namespace pipeline {

struct EdgeAdjacency {
  struct Edge {
    uint32_t a, b;  // welded vertex ids, a < b
    // Triangles on the edge; forward = the triangle traverses it a->b.
    std::vector<std::pair<uint32_t, bool>> faces;
  };
  std::vector<uint32_t> weld;  // vertex -> welded id (mesh.hpp weldByPosition)
  std::vector<Edge> edges;     // sorted by (a, b)
};
EdgeAdjacency buildEdgeAdjacency(const TriangleMesh& mesh);

// Triangle (a, b, c) faces p iff dot(cross(b - a, c - a), p - a) > 0 (SCENE.md).
std::vector<bool> trianglesFacing(const TriangleMesh& mesh, const glm::dvec3& p);

// Oriented silhouette edge: the light-facing side traverses from -> to, so
// the quad (to, from, from', to') faces out of the shadow volume.
struct SilhouetteEdge {
  uint32_t from, to;
  int multiplicity;  // > 0
};
std::vector<SilhouetteEdge> silhouetteEdges(const EdgeAdjacency& adjacency,
                                            const std::vector<bool>& facing);

// Edges that are silhouettes for some point of an area light (ids into
// adjacency.edges, ascending). Each triangle's plane sees the light wholly in
// front (all of a sphere farther than its radius, all four corners of a
// rectangle facing, all of a disk: its centre farther than the radius
// times the in-plane part of the unit plane normal), wholly behind, or
// straddling; an edge is a potential silhouette unless every triangle on it is wholly in front or
// behind and their signed counts cancel, for then they cancel for every point of the light. A point
// light (radius 0) gives exactly silhouetteEdges().
std::vector<uint32_t> potentialSilhouetteEdges(const TriangleMesh& mesh,
                                               const EdgeAdjacency& adjacency, const Light& light);

// v' = v + distance * normalize(v - light), in double, rounded to float.
glm::vec3 extrudeFrom(const glm::vec3& v, const glm::dvec3& light, double distance);

// A shadow volume in homogeneous world coordinates: finite points have w = 1
// (x, y, z exactly the mesh's floats or an extrudeFrom() result), points at
// infinity are directions v - light with w = 0 (Everitt & Kilgard 2002), which
// the camera's projection takes to finite clip coordinates; drawn with depth
// clamp, so nothing of the volume is lost to the far plane.
struct ShadowVolumeMesh {
  std::vector<glm::dvec4> positions;
  std::vector<std::array<uint32_t, 3>> triangles;
  size_t silhouette_edges = 0;  // distinct edges (before multiplicity)
  size_t side_triangles = 0;    // the first side_triangles triangles are sides
};

// The shadow volume of `mesh` from a point light. distance > 0 extrudes that
// far, distance == 0 to infinity. With caps (z-fail needs them) it is closed:
// the light cap is every light-facing triangle with the mesh's own vertices
// in the mesh's own order (so its depth is bit for bit the prepass depth),
// the dark cap the same triangles extruded, reversed. Because both caps and
// the signed side counts come from the light-facing triangles alone, the
// volume is the sum of one closed prism per light-facing triangle, closed
// even for open and non-manifold meshes.
ShadowVolumeMesh shadowVolume(const TriangleMesh& mesh, const EdgeAdjacency& adjacency,
                              const glm::dvec3& light, double distance, bool caps);

// Whether the segment from `eye` to `light` meets a triangle of `mesh`, i.e.
// the eye lies inside the mesh's shadow volume from `light` and z-pass
// counting would start at a nonzero count. Conservative: a segment passing
// within a relative 1e-7 of a triangle (its edges, its ends) counts as a hit.
bool segmentHitsMesh(const TriangleMesh& mesh, const glm::dvec3& eye, const glm::dvec3& light);

}  // namespace pipeline
