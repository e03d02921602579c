#include "pipeline/geometry.hpp"

#include <algorithm>
#include <map>

#include <glm/geometric.hpp>

namespace pipeline {

EdgeAdjacency buildEdgeAdjacency(const TriangleMesh& mesh) {
  EdgeAdjacency adj;
  adj.weld = weldByPosition(mesh);
  std::map<std::pair<uint32_t, uint32_t>, std::vector<std::pair<uint32_t, bool>>> edges;
  for (uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& t = mesh.triangles[f];
    const uint32_t v[3] = {adj.weld[t[0]], adj.weld[t[1]], adj.weld[t[2]]};
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = v[k], b = v[(k + 1) % 3];
      if (a == b) continue;  // degenerate corner: not an edge
      edges[{std::min(a, b), std::max(a, b)}].emplace_back(f, a < b);
    }
  }
  adj.edges.reserve(edges.size());
  for (auto& [key, faces] : edges)
    adj.edges.push_back({key.first, key.second, std::move(faces)});
  return adj;
}

std::vector<bool> trianglesFacing(const TriangleMesh& mesh, const glm::dvec3& p) {
  std::vector<bool> facing(mesh.triangles.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const glm::dvec3 a(mesh.positions[t[0]]), b(mesh.positions[t[1]]), c(mesh.positions[t[2]]);
    facing[i] = glm::dot(glm::cross(b - a, c - a), p - a) > 0.0;
  }
  return facing;
}

std::vector<SilhouetteEdge> silhouetteEdges(const EdgeAdjacency& adjacency,
                                            const std::vector<bool>& facing) {
  std::vector<SilhouetteEdge> out;
  for (const EdgeAdjacency::Edge& e : adjacency.edges) {
    int count = 0;
    for (const auto& [face, forward] : e.faces) {
      if (facing[face]) count += forward ? 1 : -1;
    }
    if (count > 0) out.push_back({e.a, e.b, count});
    if (count < 0) out.push_back({e.b, e.a, -count});
  }
  return out;
}

glm::vec3 extrudeFrom(const glm::vec3& v, const glm::dvec3& light, double distance) {
  const glm::dvec3 p(v);
  return glm::vec3(p + distance * glm::normalize(p - light));
}

TriangleMesh shadowVolumeSides(const TriangleMesh& mesh, const EdgeAdjacency& adjacency,
                               const glm::dvec3& light, double distance, size_t* silhouette_count) {
  const std::vector<SilhouetteEdge> sil = silhouetteEdges(adjacency, trianglesFacing(mesh, light));
  if (silhouette_count != nullptr) *silhouette_count = sil.size();
  TriangleMesh quads;
  for (const SilhouetteEdge& e : sil) {
    const glm::vec3 a = mesh.positions[e.from], b = mesh.positions[e.to];
    const glm::vec3 a2 = extrudeFrom(a, light, distance), b2 = extrudeFrom(b, light, distance);
    for (int copy = 0; copy < e.multiplicity; ++copy) {
      const uint32_t base = static_cast<uint32_t>(quads.positions.size());
      quads.positions.insert(quads.positions.end(), {b, a, a2, b2});
      quads.triangles.push_back({base, base + 1, base + 2});
      quads.triangles.push_back({base, base + 2, base + 3});
    }
  }
  return quads;
}

}  // namespace pipeline
