#include "pipeline/techniques/dcs08/dcs_edges.hpp"

#include <glm/geometric.hpp>

#include "pipeline/geometry/silhouettes.hpp"

namespace pipeline {
namespace {

shaders::DcsEdgeFaces<double> edgeFaces(const TriangleMesh& mesh, const EdgeAdjacency::Edge& edge,
                                        DcsEdgeStats& stats) {
  shaders::DcsEdgeFaces<double> f;
  for (const auto& [face, forward] : edge.faces) {
    if (f.count == shaders::kDcsMaxFaces) {
      ++stats.too_many_faces;
      break;
    }
    const auto& t = mesh.triangles[face];
    const glm::dvec3 p0(mesh.positions[t[0]]), p1(mesh.positions[t[1]]), p2(mesh.positions[t[2]]);
    glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);  // trianglesFacing's normal
    const double len = glm::length(n);
    if (len > 0.0) n /= len;
    f.planes[static_cast<size_t>(f.count)] = glm::dvec4(n, -glm::dot(n, p0));
    f.forward[static_cast<size_t>(f.count)] = forward;
    ++f.count;
  }
  return f;
}

}  // namespace

SoftShadowLight softShadowLight(const Light& l) {
  SoftShadowLight s;
  s.rect = l.type == LightType::Rect;
  s.center = l.center;
  s.radius = l.radius;
  s.half_u = l.half_u;
  s.half_v = l.half_v;
  return s;
}

std::vector<DcsEdge> dcsEdges(const VisibilityPass& pass, const SoftShadowLight& light,
                              const WedgeBounds& bounds, const SoftShadowWedgeOptions& options,
                              DcsEdgeStats& stats) {
  std::vector<DcsEdge> out;
  const Light& scene_light = pass.scene.lights[static_cast<size_t>(pass.light)];
  for (size_t o = 0; o < pass.scene.objects.size(); ++o) {
    if (!pass.scene.objects[o].casts) continue;
    const TriangleMesh& mesh = pass.scene.objects[o].mesh;
    const EdgeAdjacency& adjacency = pass.geometry.objects[o].adjacency;
    const std::vector<bool> facing = trianglesFacing(mesh, light.center);
    for (const uint32_t id : potentialSilhouetteEdges(mesh, adjacency, scene_light)) {
      const EdgeAdjacency::Edge& edge = adjacency.edges[id];
      ++stats.potential;
      int count = 0;  // the signed count from the centre (silhouetteEdges')
      for (const auto& [face, forward] : edge.faces)
        if (facing[face]) count += forward ? 1 : -1;
      stats.from_centre += count != 0;
      const SilhouetteEdge oriented =
          count < 0 ? SilhouetteEdge{edge.b, edge.a, 1} : SilhouetteEdge{edge.a, edge.b, 1};
      SoftShadowWedgeStats st;
      std::vector<SoftShadowWedge> wedges = buildSoftShadowWedges(
          mesh, {oriented}, light, bounds, pass.scene.camera.eye, options, &st);
      stats.dropped_radial += st.dropped_radial;
      stats.through_light += st.through_light;
      if (wedges.empty()) continue;
      DcsEdge e;
      e.a = glm::dvec3(mesh.positions[edge.a]);
      e.b = glm::dvec3(mesh.positions[edge.b]);
      e.faces = edgeFaces(mesh, edge, stats);
      e.object = static_cast<int>(o);
      e.wedge = std::move(wedges.front());
      out.push_back(std::move(e));
    }
  }
  return out;
}

}  // namespace pipeline
