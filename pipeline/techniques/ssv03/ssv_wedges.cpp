#include "pipeline/techniques/ssv03/ssv_wedges.hpp"

#include <cmath>
#include <map>
#include <optional>

#include <glm/geometric.hpp>

namespace pipeline {

std::array<glm::dvec3, 4> SoftShadowLight::corners() const {
  return {center - half_u - half_v, center + half_u - half_v, center + half_u + half_v,
          center - half_u + half_v};
}

std::vector<WedgePlane> SoftShadowWedge::halfPlanes(int half) const {
  std::vector<WedgePlane> p = planes;
  p.push_back(half == 0 ? quad : quad.flipped());
  return p;
}

namespace {

// Sphere: the two planes through the line (a, unit m) touching the sphere.
bool sphereFrontBack(const glm::dvec3& a, const glm::dvec3& m, const glm::dvec3& q,
                     const glm::dvec3& c, double r, std::vector<WedgePlane>& planes) {
  const glm::dvec3 w = c - a;
  const glm::dvec3 perp = w - glm::dot(w, m) * m;
  const double h = glm::length(perp);
  if (!(h > r * (1.0 + 1e-9))) return false;
  const double k = r / h, s = std::sqrt(1.0 - k * k);
  const glm::dvec3 wn = perp / h;
  planes.push_back(planeWithNormal(k * wn + s * q, a));
  planes.push_back(planeWithNormal(k * wn - s * q, a));
  return true;
}

// Sphere: the side plane at end v (edge running from v along `into`).
std::optional<WedgePlane> sphereSide(const glm::dvec3& v, const glm::dvec3& into,
                                     const glm::dvec3& c, double r) {
  const double len = glm::length(v - c);
  if (!(len > r)) return std::nullopt;
  const glm::dvec3 a = (v - c) / len;
  const glm::dvec3 out = -into - glm::dot(-into, a) * a;
  if (glm::length(out) < 1e-12) return std::nullopt;
  const double sb = r / len, cb = std::sqrt(1.0 - sb * sb);
  const glm::dvec3 n = cb * glm::normalize(out) - sb * a;
  if (glm::dot(n, into) > 0.0) return std::nullopt;  // would cut into the edge's cones
  return planeWithNormal(n, v);
}

// Rect: the planes through the line (a, b) and a corner with every corner
// on one side (the light outside); front has n . q > 0.
bool rectFrontBack(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& q,
                   const std::array<glm::dvec3, 4>& corners, std::vector<WedgePlane>& planes) {
  std::optional<WedgePlane> front, back;
  for (const glm::dvec3& k : corners) {
    const glm::dvec3 n = glm::cross(b - a, k - a);
    if (glm::length(n) < 1e-14) continue;
    WedgePlane p = planeWithNormal(n, a);
    double lo = 0.0, hi = 0.0;
    for (const glm::dvec3& o : corners) {
      const double d = p.distance(o);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    const double tol = 1e-12 * glm::length(b - a);
    if (lo < -tol && hi > tol) continue;  // corners on both sides
    if (lo < -tol) p = p.flipped();       // the light on the positive side
    (glm::dot(p.n, q) > 0.0 ? front : back) = p;
  }
  if (!front || !back) return false;
  planes.push_back(*front);
  planes.push_back(*back);
  return true;
}

// Rect: the faces of the light's pyramid reflected through v that lean out
// of the edge.
int rectSides(const glm::dvec3& v, const glm::dvec3& into, const std::array<glm::dvec3, 4>& corners,
              const glm::dvec3& c, std::vector<WedgePlane>& planes) {
  int added = 0;
  for (int i = 0; i < 4; ++i) {
    const glm::dvec3 d0 = v - corners[i], d1 = v - corners[(i + 1) % 4];
    const glm::dvec3 n = glm::cross(d0, d1);
    if (glm::length(n) < 1e-14) continue;
    const WedgePlane p = orientedAway(planeWithNormal(n, v), v + (v - c));
    if (glm::dot(p.n, into) < 0.0) {
      planes.push_back(p);
      ++added;
    }
  }
  return added;
}

}  // namespace

std::vector<SoftShadowWedge> buildSoftShadowWedges(const TriangleMesh& mesh,
                                                   const EdgeAdjacency& adjacency,
                                                   const SoftShadowLight& light,
                                                   const WedgeBounds& bounds, const glm::dvec3& eye,
                                                   const SoftShadowWedgeOptions& options,
                                                   SoftShadowWedgeStats* stats) {
  return buildSoftShadowWedges(mesh,
                               silhouetteEdges(adjacency, trianglesFacing(mesh, light.center)),
                               light, bounds, eye, options, stats);
}

std::vector<std::vector<SilhouetteEdge>> silhouetteLoops(const std::vector<SilhouetteEdge>& edges) {
  std::map<uint32_t, uint32_t> parent;
  auto find = [&](uint32_t v) {
    while (parent[v] != v)
      v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const SilhouetteEdge& e : edges) {
    parent.emplace(e.from, e.from);
    parent.emplace(e.to, e.to);
  }
  for (const SilhouetteEdge& e : edges) {
    const uint32_t a = find(e.from), b = find(e.to);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<std::vector<SilhouetteEdge>> loops;
  std::map<uint32_t, size_t> loop_of;
  for (const SilhouetteEdge& e : edges) {
    const auto [it, fresh] = loop_of.emplace(find(e.from), loops.size());
    if (fresh) loops.emplace_back();
    loops[it->second].push_back(e);
  }
  return loops;
}

std::vector<SoftShadowWedge> buildSoftShadowWedges(const TriangleMesh& mesh,
                                                   const std::vector<SilhouetteEdge>& sil,
                                                   const SoftShadowLight& light,
                                                   const WedgeBounds& bounds, const glm::dvec3& eye,
                                                   const SoftShadowWedgeOptions& options,
                                                   SoftShadowWedgeStats* stats) {
  SoftShadowWedgeStats st;
  const glm::dvec3 c = light.center;
  const bool rect = light.rect && options.tight_rect;
  const double r =
      light.rect ? glm::length(light.half_u + light.half_v) : light.radius;  // bounding sphere
  const std::array<glm::dvec3, 4> corners = light.corners();
  st.silhouette_edges = sil.size();
  std::vector<SoftShadowWedge> wedges;
  for (const SilhouetteEdge& e : sil) {
    SoftShadowWedge w;
    w.e0 = glm::dvec3(mesh.positions[e.from]);
    w.e1 = glm::dvec3(mesh.positions[e.to]);
    const glm::dvec3 qn = glm::cross(w.e0 - w.e1, w.e0 - c);
    const double edge_len = glm::length(w.e1 - w.e0);
    if (!(glm::length(qn) > 1e-12 * edge_len * glm::length(w.e0 - c))) {
      st.dropped_radial += static_cast<size_t>(e.multiplicity);
      continue;
    }
    const glm::dvec3 q = glm::normalize(qn);  // out of the volume (silhouettes.hpp's quad)
    w.quad = planeWithNormal(q, w.e0);
    // The far end moved towards c to the near end's distance.
    glm::dvec3 a = w.e0, b = w.e1;
    const double la = glm::length(a - c), lb = glm::length(b - c);
    if (la != lb) ++st.moved_ends;
    if (lb > la) {
      b = c + (b - c) * (la / lb);
    } else if (la > lb) {
      a = c + (a - c) * (lb / la);
    }
    const glm::dvec3 m = glm::normalize(b - a);
    const bool ok =
        rect ? rectFrontBack(a, b, q, corners, w.planes) : sphereFrontBack(a, m, q, c, r, w.planes);
    if (!ok) {
      w.planes.clear();
      w.through_light = true;
      ++st.through_light;
    } else {
      for (int end = 0; end < 2; ++end) {
        const glm::dvec3 v = end == 0 ? a : b;
        const glm::dvec3 into = end == 0 ? m : -m;
        if (rect) {
          if (rectSides(v, into, corners, c, w.planes) == 0) ++st.open_ends;
        } else if (const auto side = sphereSide(v, into, c, r)) {
          w.planes.push_back(*side);
        } else {
          ++st.open_ends;
        }
      }
    }
    std::vector<Polygon> solid = boxFaces(bounds);
    for (const WedgePlane& p : w.planes)
      solid = clipSolid(solid, p);
    for (int half = 0; half < 2; ++half) {
      triangulate(clipSolid(solid, half == 0 ? w.quad : w.quad.flipped()), w.halves[half]);
      bool inside = true;
      const double scale = glm::length(bounds.hi - bounds.lo);
      for (const WedgePlane& p : w.halfPlanes(half))
        inside = inside && p.distance(eye) <= 1e-9 * scale;
      w.eye_inside[half] = inside;
      st.triangles += w.halves[half].size() / 3;
    }
    for (int copy = 0; copy < e.multiplicity; ++copy)
      wedges.push_back(w);
  }
  st.wedges = wedges.size();
  if (stats != nullptr) *stats = st;
  return wedges;
}

}  // namespace pipeline
