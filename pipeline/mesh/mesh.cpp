#include "pipeline/mesh/mesh.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <unordered_map>

#include "pipeline/scene/input_error.hpp"

namespace pipeline {

void validateMesh(const TriangleMesh& mesh, const std::string& where) {
  if (mesh.positions.empty() || mesh.triangles.empty()) {
    throw InputError(where + ": empty mesh (" + std::to_string(mesh.positions.size()) +
                     " vertices, " + std::to_string(mesh.triangles.size()) + " triangles)");
  }
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3& p = mesh.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw InputError(where + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  if (!mesh.uvs.empty() && mesh.uvs.size() != mesh.positions.size()) {
    throw InputError(where + ": " + std::to_string(mesh.uvs.size()) + " texture coordinates for " +
                     std::to_string(mesh.positions.size()) + " vertices");
  }
  for (const glm::vec2& uv : mesh.uvs) {
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) {
      throw InputError(where + ": a texture coordinate is not finite");
    }
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (uint32_t v : mesh.triangles[t]) {
      if (v >= mesh.positions.size()) {
        throw InputError(where + ": triangle " + std::to_string(t) + " uses vertex " +
                         std::to_string(v) + " of " + std::to_string(mesh.positions.size()));
      }
    }
  }
}

std::vector<uint32_t> weldByPosition(const TriangleMesh& mesh) {
  struct Key {
    uint32_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    size_t operator()(const Key& k) const {
      return (size_t{k.x} * 0x9E3779B1u) ^ (size_t{k.y} * 0x85EBCA77u) ^
             (size_t{k.z} * 0xC2B2AE3Du);
    }
  };
  // +0 and -0 are one position.
  auto bits = [](float f) { return std::bit_cast<uint32_t>(f == 0.0f ? 0.0f : f); };
  std::unordered_map<Key, uint32_t, Hash> first;
  std::vector<uint32_t> weld(mesh.positions.size());
  for (uint32_t i = 0; i < mesh.positions.size(); ++i) {
    const glm::vec3& p = mesh.positions[i];
    weld[i] = first.try_emplace(Key{bits(p.x), bits(p.y), bits(p.z)}, i).first->second;
  }
  return weld;
}

MeshTopology analyzeTopology(const TriangleMesh& mesh) {
  const std::vector<uint32_t> weld = weldByPosition(mesh);
  MeshTopology topo;
  for (uint32_t i = 0; i < weld.size(); ++i)
    topo.vertices += weld[i] == i;
  // Per welded edge (lo, hi): triangles traversing it lo->hi and hi->lo.
  std::map<std::pair<uint32_t, uint32_t>, std::array<uint32_t, 2>> uses;
  for (const auto& t : mesh.triangles) {
    const uint32_t v[3] = {weld[t[0]], weld[t[1]], weld[t[2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) {
      ++topo.degenerate_triangles;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = v[k], b = v[(k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}][a < b ? 0 : 1];
    }
  }
  topo.edges = uses.size();
  for (const auto& [edge, n] : uses) {
    const uint32_t total = n[0] + n[1];
    topo.boundary_edges += total == 1;
    topo.nonmanifold_edges += total > 2;
    topo.inconsistent_edges += total == 2 && n[0] != 1;
  }
  return topo;
}

}  // namespace pipeline
