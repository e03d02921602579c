#include "pipeline/geometry/volume_counts.hpp"

#include <glm/geometric.hpp>

namespace pipeline {

using glm::dvec3;

bool segmentCrossesTriangle(const dvec3& o, const dvec3& d, const dvec3& a, const dvec3& b,
                            const dvec3& c) {
  const dvec3 e1 = b - a, e2 = c - a;
  const dvec3 p = glm::cross(d, e2);
  const double det = glm::dot(e1, p);
  if (det == 0.0) return false;
  const double inv = 1.0 / det;
  const dvec3 s = o - a;
  const double u = glm::dot(s, p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(d, q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  const double t = glm::dot(e2, q) * inv;
  return t > 0.0 && t < 1.0;
}

void addSilhouetteQuads(const TriangleMesh& mesh, const std::vector<SilhouetteEdge>& edges,
                        const dvec3& c, double far, VolumeQuads& out) {
  for (const SilhouetteEdge& e : edges) {
    const dvec3 a(mesh.positions[e.from]), b(mesh.positions[e.to]);
    const dvec3 fa = a + far * glm::normalize(a - c), fb = b + far * glm::normalize(b - c);
    for (int copy = 0; copy < e.multiplicity; ++copy) {
      out.triangles.push_back({b, a, fa});
      out.triangles.push_back({b, fa, fb});
    }
  }
}

int volumesHoldingEye(const Scene& scene, const dvec3& eye, const dvec3& c,
                      const std::vector<int>& weights) {
  int count = 0;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    if (!o.casts) continue;
    const int weight = weights.empty() ? 1 : weights[i];
    for (const auto& t : o.mesh.triangles) {
      const dvec3 a(o.mesh.positions[t[0]]), b(o.mesh.positions[t[1]]), v(o.mesh.positions[t[2]]);
      if (glm::dot(glm::cross(b - a, v - a), c - eye) > 0.0 &&
          segmentCrossesTriangle(eye, c - eye, a, b, v))
        count += weight;
    }
  }
  return count;
}

int volumeCount(const VolumeQuads& quads, const dvec3& eye, const dvec3& p) {
  int count = quads.eye_count;
  const dvec3 d = p - eye;
  for (const auto& t : quads.triangles) {
    if (!segmentCrossesTriangle(eye, d, t[0], t[1], t[2])) continue;
    count += glm::dot(glm::cross(t[1] - t[0], t[2] - t[0]), d) < 0.0 ? 1 : -1;
  }
  return count;
}

VolumeQuads casterVolumeQuads(const Scene& scene,
                              const std::function<const EdgeAdjacency&(size_t)>& adjacency,
                              const glm::dvec3& eye, const glm::dvec3& c, double far,
                              const std::vector<int>& weights) {
  VolumeQuads quads;
  quads.eye_count = volumesHoldingEye(scene, eye, c, weights);
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (!scene.objects[i].casts) continue;
    const TriangleMesh& mesh = scene.objects[i].mesh;
    const std::vector<SilhouetteEdge> edges =
        silhouetteEdges(adjacency(i), trianglesFacing(mesh, c));
    for (int w = 0; w < (weights.empty() ? 1 : weights[i]); ++w)
      addSilhouetteQuads(mesh, edges, c, far, quads);
  }
  return quads;
}

}  // namespace pipeline
