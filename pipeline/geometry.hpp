// Geometry the shadow techniques share, computed on the CPU in double:
// edge adjacency (built once per mesh, vertices welded by position), which
// triangles face a point, the silhouette edges with respect to a point, and
// shadow-volume side quads extruded from it. Open boundaries and
// non-manifold edges are handled the robust way (Everitt & Kilgard 2002;
// Forest et al. 2008): each light-facing triangle on an edge contributes its
// own signed count, +1 traversing it a->b and -1 b->a, and an edge with net
// count k becomes |k| quads; a closed manifold mesh gives k in {-1, 0, 1}.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/mesh.hpp"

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

// v' = v + distance * normalize(v - light), in double, rounded to float.
glm::vec3 extrudeFrom(const glm::vec3& v, const glm::dvec3& light, double distance);

// Side quads of the z-pass shadow volume of `mesh` from a point light: two
// triangles (q0, q1, q2), (q0, q2, q3) per quad, `multiplicity` copies each.
TriangleMesh shadowVolumeSides(const TriangleMesh& mesh, const EdgeAdjacency& adjacency,
                               const glm::dvec3& light, double distance,
                               size_t* silhouette_count = nullptr);

}  // namespace pipeline
