#include "pipeline/geometry/silhouettes.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>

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

std::vector<uint32_t> potentialSilhouetteEdges(const TriangleMesh& mesh,
                                               const EdgeAdjacency& adjacency, const Light& light) {
  enum Side : uint8_t { kBehind, kFront, kStraddles };
  std::vector<glm::dvec3> corners;  // rect lights
  if (light.type == LightType::Rect) {
    for (double su : {-1.0, 1.0})
      for (double sv : {-1.0, 1.0})
        corners.push_back(light.center + su * light.half_u + sv * light.half_v);
  }
  // A disk reaches r |n - (n . m) m| off its centre along n (m its unit
  // normal): the component of n in the disk's plane; a sphere r |n|.
  const bool disk = light.type == LightType::Disk && light.radius > 0.0;
  const glm::dvec3 m = disk ? light.normal() : glm::dvec3(0.0);
  std::vector<Side> side(mesh.triangles.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const glm::dvec3 a(mesh.positions[t[0]]), b(mesh.positions[t[1]]), c(mesh.positions[t[2]]);
    const glm::dvec3 n = glm::cross(b - a, c - a);  // as trianglesFacing, unnormalised
    if (!corners.empty()) {
      int facing = 0;
      for (const glm::dvec3& q : corners)
        facing += glm::dot(n, q - a) > 0.0;
      side[i] = facing == 4 ? kFront : facing == 0 ? kBehind : kStraddles;
      continue;
    }
    const double d = glm::dot(n, light.center - a);
    const glm::dvec3 in_plane = disk ? n - glm::dot(n, m) * m : n;
    const double reach = light.radius * glm::length(in_plane);
    if (light.radius == 0.0)
      side[i] = d > 0.0 ? kFront : kBehind;
    else
      side[i] = d > reach ? kFront : d < -reach ? kBehind : kStraddles;
  }
  std::vector<uint32_t> out;
  for (uint32_t e = 0; e < adjacency.edges.size(); ++e) {
    int count = 0;
    bool straddles = false;
    for (const auto& [face, forward] : adjacency.edges[e].faces) {
      straddles |= side[face] == kStraddles;
      if (side[face] == kFront) count += forward ? 1 : -1;
    }
    if (straddles || count != 0) out.push_back(e);
  }
  return out;
}

glm::vec3 extrudeFrom(const glm::vec3& v, const glm::dvec3& light, double distance) {
  const glm::dvec3 p(v);
  return glm::vec3(p + distance * glm::normalize(p - light));
}

ShadowVolumeMesh shadowVolume(const TriangleMesh& mesh, const EdgeAdjacency& adjacency,
                              const glm::dvec3& light, double distance, bool caps) {
  const std::vector<bool> facing = trianglesFacing(mesh, light);
  const std::vector<SilhouetteEdge> sil = silhouetteEdges(adjacency, facing);
  ShadowVolumeMesh volume;
  volume.silhouette_edges = sil.size();
  auto point = [](const glm::vec3& v) { return glm::dvec4(glm::dvec3(v), 1.0); };
  auto far = [&](const glm::vec3& v) {
    return distance > 0.0 ? point(extrudeFrom(v, light, distance))
                          : glm::dvec4(glm::dvec3(v) - light, 0.0);
  };
  for (const SilhouetteEdge& e : sil) {
    const glm::vec3 a = mesh.positions[e.from], b = mesh.positions[e.to];
    for (int copy = 0; copy < e.multiplicity; ++copy) {
      const auto base = static_cast<uint32_t>(volume.positions.size());
      volume.positions.insert(volume.positions.end(), {point(b), point(a), far(a), far(b)});
      volume.triangles.push_back({base, base + 1, base + 2});
      volume.triangles.push_back({base, base + 2, base + 3});
    }
  }
  volume.side_triangles = volume.triangles.size();
  if (!caps) return volume;
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (!facing[f]) continue;
    const auto& t = mesh.triangles[f];
    const auto base = static_cast<uint32_t>(volume.positions.size());
    for (uint32_t v : t)
      volume.positions.push_back(point(mesh.positions[v]));
    for (uint32_t v : t)
      volume.positions.push_back(far(mesh.positions[v]));
    volume.triangles.push_back({base, base + 1, base + 2});
    volume.triangles.push_back({base + 3, base + 5, base + 4});
  }
  return volume;
}

bool segmentHitsMesh(const TriangleMesh& mesh, const glm::dvec3& eye, const glm::dvec3& light) {
  constexpr double kMargin = 1e-7;
  const glm::dvec3 d = light - eye;
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t[0]]), b(mesh.positions[t[1]]), c(mesh.positions[t[2]]);
    // Moller-Trumbore, both sides: the segment eye + s d, s in [0, 1].
    const glm::dvec3 e1 = b - a, e2 = c - a;
    const glm::dvec3 q = glm::cross(d, e2);
    const double det = glm::dot(e1, q);
    const double scale = glm::length(e1) * glm::length(e2) * glm::length(d);
    if (std::abs(det) <= kMargin * scale) {
      // Parallel (or degenerate): count it when the segment is close to the
      // triangle's plane and its box, the conservative answer.
      const glm::dvec3 n = glm::cross(e1, e2);
      const double nl = glm::length(n);
      const double dist = nl > 0.0 ? std::abs(glm::dot(n, eye - a)) / nl : 0.0;
      const glm::dvec3 lo = glm::min(glm::min(a, b), c), hi = glm::max(glm::max(a, b), c);
      const glm::dvec3 slo = glm::min(eye, light), shi = glm::max(eye, light);
      const double tol = kMargin * (glm::length(d) + glm::length(hi - lo));
      const bool boxes = glm::all(glm::lessThanEqual(slo, hi + tol)) &&
                         glm::all(glm::lessThanEqual(lo - tol, shi));
      if (boxes && dist <= tol) return true;
      continue;
    }
    const glm::dvec3 s = eye - a;
    const double u = glm::dot(s, q) / det;
    const glm::dvec3 r = glm::cross(s, e1);
    const double v = glm::dot(d, r) / det;
    const double h = glm::dot(e2, r) / det;
    if (u >= -kMargin && v >= -kMargin && u + v <= 1.0 + kMargin && h >= -kMargin &&
        h <= 1.0 + kMargin)
      return true;
  }
  return false;
}

}  // namespace pipeline
