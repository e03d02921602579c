// Triangle meshes as the pipeline holds them, and the checks every mesh
// passes at load time: finite coordinates, indices in range, not empty
// (errors), and its topology (open boundary and non-manifold edges, counted
// and reported, because the shadow-volume techniques need to know).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace pipeline {

struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<glm::vec2> uvs;  // empty, or one per position
};

// Throws InputError("WHERE: what") for an empty mesh, a non-finite
// coordinate or an index out of range.
void validateMesh(const TriangleMesh& mesh, const std::string& where);

// Edges of the mesh with its vertices welded by exact position (a mesh with
// seams split for texture coordinates is still one surface).
struct MeshTopology {
  size_t vertices = 0;              // distinct positions
  size_t edges = 0;                 // distinct welded edges
  size_t boundary_edges = 0;        // on one triangle only
  size_t nonmanifold_edges = 0;     // on more than two triangles
  size_t inconsistent_edges = 0;    // two triangles traversing it the same way
  size_t degenerate_triangles = 0;  // two welded corners coincide
  bool closed() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
  bool manifold() const { return nonmanifold_edges == 0 && inconsistent_edges == 0; }
};
MeshTopology analyzeTopology(const TriangleMesh& mesh);

// Vertex ids after welding by exact position: weld[i] is the smallest index
// with the same coordinates as vertex i.
std::vector<uint32_t> weldByPosition(const TriangleMesh& mesh);

}  // namespace pipeline
