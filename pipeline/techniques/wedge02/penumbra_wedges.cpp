#include "pipeline/techniques/wedge02/penumbra_wedges.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

#include <glm/geometric.hpp>

#include "pipeline/geometry/convex_solid.hpp"
#include "pipeline/geometry/deterministic_math.hpp"

namespace pipeline {
namespace {

// A point of w's edge away from its left end (from_left) or its right one:
// the midpoint, or for the zero-length edges of the extra wedges at an
// acute vertex, a step along the edge direction.
glm::dvec3 edgeInterior(const PenumbraWedge& w, bool from_left) {
  if (w.e0 != w.e1) return 0.5 * (w.e0 + w.e1);
  return from_left ? w.e0 + w.edge_dir : w.e1 - w.edge_dir;
}

// The end of wedge w at vertex v with a plane of its own: spanned by v - c
// and the quad normal, interpolation direction the quad normal.
void ownSide(PenumbraWedge& w, bool left, const glm::dvec3& c) {
  const glm::dvec3 v = left ? w.e0 : w.e1;
  const glm::dvec3 mid = edgeInterior(w, left);
  const WedgePlane p = orientedAway(planeWithNormal(glm::cross(v - c, w.quad_normal), v), mid);
  (left ? w.left : w.right) = p;
  (left ? w.left_dir : w.right_dir) = inPlane(w.quad_normal, p.n);
  (left ? w.left_shared : w.right_shared) = false;
}

// The side plane shared by `in` (ending at v) and `out` (starting there):
// the paper's, spanned by the front planes' and the back planes' lines of
// intersection, or (through_light) the plane through v and the light centre
// that holds their averaged quad normal. False when it is degenerate or
// both wedges lie on one side of it.
bool sharedSide(PenumbraWedge& in, PenumbraWedge& out, const glm::dvec3& c, bool through_light) {
  const glm::dvec3 v = in.e1;
  constexpr double kTiny = 1e-9;
  glm::dvec3 n;
  if (through_light) {
    n = glm::cross(v - c, in.quad_normal + out.quad_normal);
  } else {
    glm::dvec3 df = glm::cross(in.front.n, out.front.n);
    glm::dvec3 db = glm::cross(in.back.n, out.back.n);
    if (glm::length(df) < kTiny || glm::length(db) < kTiny) return false;
    if (glm::dot(df, v - c) < 0.0) df = -df;
    if (glm::dot(db, v - c) < 0.0) db = -db;
    n = glm::cross(glm::normalize(df), glm::normalize(db));
  }
  if (glm::length(n) < kTiny) return false;
  // A plane far from perpendicular to either edge as the light sees them
  // (directions without their component along v - c) would make a fan of
  // the wedge (sharp turns of a zig-zag silhouette): each end keeps its own.
  constexpr double kMinCos = 0.5;
  const glm::dvec3 nn = glm::normalize(n);
  const glm::dvec3 view = glm::normalize(v - c);
  auto seen = [&](const glm::dvec3& u) { return glm::normalize(u - glm::dot(u, view) * view); };
  if (std::abs(glm::dot(nn, seen(in.edge_dir))) < kMinCos ||
      std::abs(glm::dot(nn, seen(out.edge_dir))) < kMinCos)
    return false;
  const WedgePlane p = orientedAway(planeWithNormal(n, v), edgeInterior(in, false));
  WedgePlane q = p;
  q.n = -p.n;
  q.d = -p.d;
  if (q.distance(edgeInterior(out, true)) > 0.0) return false;  // a fold: both on one side
  const glm::dvec3 dir = inPlane(in.quad_normal + out.quad_normal, p.n);
  in.right = p;
  in.right_dir = dir;
  // Skipping s on a plane through the light would be wrong: the two wedges'
  // faces do not meet exactly on it, so the values need not cancel.
  in.right_shared = !through_light;
  out.left = q;
  out.left_dir = dir;
  out.left_shared = !through_light;
  return true;
}

}  // namespace

bool insideWedge(const PenumbraWedge& w, const glm::dvec3& p, double eps) {
  return w.front.distance(p) <= eps && w.back.distance(p) <= eps && w.left.distance(p) <= eps &&
         w.right.distance(p) <= eps;
}

double wedgeLightIntensity(const PenumbraWedge& w, const glm::dvec3& p) {
  auto along = [&](const WedgePlane& plane, const glm::dvec3& dir) {
    return std::abs(plane.distance(p) / glm::dot(plane.n, dir));
  };
  auto ratio = [](double num, double den) { return den > 0.0 ? num / den : 0.5; };
  const double sl =
      ratio(along(w.back, w.left_dir), along(w.front, w.left_dir) + along(w.back, w.left_dir));
  const double sr =
      ratio(along(w.back, w.right_dir), along(w.front, w.right_dir) + along(w.back, w.right_dir));
  const double tl = along(w.left, w.edge_dir), tr = along(w.right, w.edge_dir);
  const double s = tl + tr > 0.0 ? (tr * sl + tl * sr) / (tr + tl) : 0.5 * (sl + sr);
  return std::clamp(s, 0.0, 1.0);
}

namespace {

// Whether edge (a, b) lies nearly along the light direction. Symmetric in a
// and b: against the direction to the edge's midpoint.
struct ParallelToLight {
  const TriangleMesh& mesh;
  glm::dvec3 c;
  double sin_limit;
  bool operator()(uint32_t a, uint32_t b) const {
    const glm::dvec3 e0(mesh.positions[a]), e1(mesh.positions[b]);
    const glm::dvec3 mid = 0.5 * (e0 + e1);
    return glm::length(glm::cross(glm::normalize(e1 - e0), glm::normalize(mid - c))) < sin_limit;
  }
};

// Vertices welded where a dropped parallel edge joined them.
struct EdgeWelds {
  std::map<uint32_t, uint32_t> merged;
  uint32_t find(uint32_t v) const {
    for (auto it = merged.find(v); it != merged.end() && it->second != v; it = merged.find(v))
      v = it->second;
    return v;
  }
};

// Edges nearly along the light direction are dropped; their two ends
// become one vertex, so the neighbours are shortened or lengthened to meet
// there and the loop stays closed. The kept end is the one nearer the
// light unless that turns a neighbour moved to it parallel too.
EdgeWelds weldParallelEdges(const TriangleMesh& mesh, const std::vector<SilhouetteEdge>& sil,
                            const glm::dvec3& c, const ParallelToLight& parallel,
                            const WedgeOptions& options, WedgeStats& st) {
  std::map<uint32_t, std::vector<uint32_t>> incident;  // vertex -> other ends of its edges
  for (const SilhouetteEdge& e : sil) {
    incident[e.from].push_back(e.to);
    incident[e.to].push_back(e.from);
  }
  EdgeWelds welds;
  for (const SilhouetteEdge& e : sil) {
    if (!parallel(e.from, e.to)) continue;
    st.dropped_parallel += static_cast<size_t>(e.multiplicity);
    if (!options.connect_parallel) continue;
    const uint32_t a = welds.find(e.from), b = welds.find(e.to);
    if (a == b) continue;
    const double da = glm::length(glm::dvec3(mesh.positions[a]) - c);
    const double db = glm::length(glm::dvec3(mesh.positions[b]) - c);
    // Would the edges at `gone` stay clear of the light direction, moved to `kept`?
    auto moves_well = [&](uint32_t kept, uint32_t gone) {
      for (uint32_t other : incident[gone]) {
        const uint32_t o = welds.find(other);
        if (o != kept && o != gone && parallel(kept, o)) return false;
      }
      return true;
    };
    bool keep_a = da < db || (da == db && a < b);
    if (!moves_well(keep_a ? a : b, keep_a ? b : a) && moves_well(keep_a ? b : a, keep_a ? a : b))
      keep_a = !keep_a;
    welds.merged[keep_a ? b : a] = keep_a ? a : b;
    welds.merged.emplace(keep_a ? a : b, keep_a ? a : b);
  }
  return welds;
}

// One wedge per kept silhouette edge (multiplicity copies), between its
// welded ends: front and back planes through the edge tangent to the light.
void edgeWedges(const TriangleMesh& mesh, const std::vector<SilhouetteEdge>& sil,
                const glm::dvec3& c, double r, const EdgeWelds& welds,
                const ParallelToLight& parallel, WedgeStats& st, std::vector<PenumbraWedge>& wedges,
                std::vector<std::pair<uint32_t, uint32_t>>& ends) {
  for (const SilhouetteEdge& e : sil) {
    if (parallel(e.from, e.to)) continue;
    const uint32_t from = welds.find(e.from), to = welds.find(e.to);
    if (from != e.from || to != e.to) {
      if (from == to || parallel(from, to)) {
        st.dropped_parallel += static_cast<size_t>(e.multiplicity);
        continue;
      }
      st.connected += static_cast<size_t>(e.multiplicity);
    }
    const glm::dvec3 e0(mesh.positions[from]), e1(mesh.positions[to]);
    const glm::dvec3 u = glm::normalize(e1 - e0);
    PenumbraWedge w;
    w.e0 = e0;
    w.e1 = e1;
    w.edge_dir = u;
    // The quad (e1, e0, e0', e1') faces out of the volume (silhouettes.hpp).
    w.quad_normal = glm::normalize(glm::cross(e0 - e1, e0 - c));
    const glm::dvec3 mid = 0.5 * (e0 + e1);
    const glm::dvec3 beyond = mid + (mid - c);  // on the quad, inside the wedge
    w.front = orientedAway(planeThrough(e0, e1, c - r * w.quad_normal), beyond);
    w.back = orientedAway(planeThrough(e0, e1, c + r * w.quad_normal), beyond);
    for (int copy = 0; copy < e.multiplicity; ++copy) {
      wedges.push_back(w);
      ends.emplace_back(from, to);
    }
  }
}

struct Joint {
  size_t in, out;  // the wedge ending at the vertex, the one starting there
};

// Pairs each vertex's incoming wedges with its outgoing ones, in order.
std::vector<Joint> pairJoints(const std::vector<std::pair<uint32_t, uint32_t>>& ends) {
  std::map<uint32_t, std::vector<size_t>> incoming, outgoing;
  for (size_t i = 0; i < ends.size(); ++i) {
    outgoing[ends[i].first].push_back(i);
    incoming[ends[i].second].push_back(i);
  }
  std::vector<Joint> joints;
  for (const auto& [v, ins] : incoming) {
    const auto it = outgoing.find(v);
    if (it == outgoing.end()) continue;
    const size_t pairs = std::min(ins.size(), it->second.size());
    for (size_t k = 0; k < pairs; ++k) {
      if (ins[k] != it->second[k]) joints.push_back({ins[k], it->second[k]});
    }
  }
  return joints;
}

// Joint j as a chain of m + 1 joints through m extra wedges with a
// zero-length edge at its vertex v, their quad normals turned from the
// incoming edge's to the outgoing one's about the axis v - c in equal
// steps, each edge direction cross(n, v - c).
void chainJoint(const Joint& j, int m, const glm::dvec3& c, double r, WedgeStats& st,
                std::vector<PenumbraWedge>& wedges,
                std::vector<std::pair<uint32_t, uint32_t>>& ends, std::vector<Joint>& chained) {
  const PenumbraWedge a = wedges[j.in], b = wedges[j.out];
  const glm::dvec3 v = a.e1;
  const glm::dvec3 axis = glm::normalize(v - c);
  const glm::dvec3 x = a.quad_normal, y = glm::cross(axis, x);
  const double phi = deterministicAtan2(glm::dot(b.quad_normal, y), glm::dot(b.quad_normal, x));
  size_t prev = j.in;
  for (int k = 1; k <= m; ++k) {
    const SinCos sc = deterministicSinCos(phi * k / (m + 1));
    PenumbraWedge w;
    w.e0 = w.e1 = v;
    w.quad_normal = glm::normalize(sc.cos * x + sc.sin * y);
    w.edge_dir = glm::normalize(glm::cross(w.quad_normal, v - c));
    const glm::dvec3 beyond = v + (v - c);
    w.front = orientedAway(planeThrough(v, v + w.edge_dir, c - r * w.quad_normal), beyond);
    w.back = orientedAway(planeThrough(v, v + w.edge_dir, c + r * w.quad_normal), beyond);
    wedges.push_back(w);
    ends.emplace_back(ends[j.in].second, ends[j.in].second);
    chained.push_back({prev, wedges.size() - 1});
    prev = wedges.size() - 1;
    ++st.extra_wedges;
  }
  chained.push_back({prev, j.out});
}

// Extra wedges at acute vertices (the paper's Figure 7): the joints whose
// silhouette turns sharper than acute_degrees as the light sees it become
// chains through acute_wedges extra wedges.
std::vector<Joint> chainAcuteVertices(const std::vector<Joint>& joints, const glm::dvec3& c,
                                      double r, const WedgeOptions& options, WedgeStats& st,
                                      std::vector<PenumbraWedge>& wedges,
                                      std::vector<std::pair<uint32_t, uint32_t>>& ends) {
  const double cos_limit = deterministicSinCos(degreesToRadians(options.acute_degrees)).cos;
  std::vector<Joint> chained;
  for (const Joint& j : joints) {
    const PenumbraWedge& a = wedges[j.in];
    const PenumbraWedge& b = wedges[j.out];
    const glm::dvec3 axis = glm::normalize(a.e1 - c);
    auto seen = [&](const glm::dvec3& u) {
      const glm::dvec3 p = u - glm::dot(u, axis) * axis;
      return glm::length(p) > 1e-12 ? glm::normalize(p) : glm::dvec3(0.0);
    };
    // The silhouette's interior angle at v as the light sees it.
    const double cos_turn = glm::dot(seen(-a.edge_dir), seen(b.edge_dir));
    if (!(cos_turn > cos_limit)) {
      chained.push_back(j);
      continue;
    }
    ++st.acute_vertices;
    chainJoint(j, options.acute_wedges, c, r, st, wedges, ends, chained);
  }
  return chained;
}

// Side planes crossing beyond the edge: the far points of its ends (as far
// as the bounds reach) on the wrong side of the opposite side plane.
bool sidesCross(const PenumbraWedge& w, const glm::dvec3& c, double reach) {
  const glm::dvec3 far0 = w.e0 + reach * glm::normalize(w.e0 - c);
  const glm::dvec3 far1 = w.e1 + reach * glm::normalize(w.e1 - c);
  return w.right.distance(far0) > 0.0 || w.left.distance(far1) > 0.0;
}

// The side planes: shared at each joint where sharedSide allows, each
// wedge's own elsewhere. The paper's planes first; where a wedge's sides
// cross, both its joints take the plane through the light centre instead
// (those meet on the line c + t n, at the light, not beyond the edge), and
// the planes are rebuilt.
// Returns which joints share a plane.
std::vector<bool> buildSidePlanes(std::vector<PenumbraWedge>& wedges,
                                  const std::vector<Joint>& joints, const glm::dvec3& c,
                                  double reach, const WedgeOptions& options, WedgeStats& st) {
  std::vector<bool> shared(joints.size(), false);
  auto build = [&](const std::vector<bool>& through_light) {
    std::vector<bool> left_done(wedges.size(), false), right_done(wedges.size(), false);
    st.shared_sides = st.own_sides = 0;
    for (size_t j = 0; j < joints.size(); ++j) {
      const auto [a, b] = joints[j];
      shared[j] =
          !options.independent_sides && sharedSide(wedges[a], wedges[b], c, through_light[j]);
      if (shared[j]) {
        right_done[a] = left_done[b] = true;
        ++st.shared_sides;
      }
    }
    for (size_t i = 0; i < wedges.size(); ++i) {
      if (!left_done[i]) ownSide(wedges[i], true, c), ++st.own_sides;
      if (!right_done[i]) ownSide(wedges[i], false, c), ++st.own_sides;
    }
  };
  std::vector<bool> through_light(joints.size(), !options.paper_sides);
  build(through_light);
  std::vector<size_t> joint_of_left(wedges.size(), SIZE_MAX),
      joint_of_right(wedges.size(), SIZE_MAX);
  for (size_t j = 0; j < joints.size(); ++j) {
    joint_of_right[joints[j].in] = j;
    joint_of_left[joints[j].out] = j;
  }
  bool changed = false;
  for (size_t i = 0; i < wedges.size(); ++i) {
    if (!sidesCross(wedges[i], c, reach)) continue;
    for (const size_t j : {joint_of_left[i], joint_of_right[i]}) {
      if (j != SIZE_MAX && !through_light[j]) through_light[j] = changed = true;
    }
  }
  if (changed) build(through_light);
  st.light_sides = 0;
  for (bool b : through_light)
    st.light_sides += b;
  return shared;
}

// Solids: the bounds cut by each wedge's four planes.
void cutSolids(std::vector<PenumbraWedge>& wedges, const WedgeBounds& bounds, const glm::dvec3& c,
               double reach, WedgeStats& st) {
  for (PenumbraWedge& w : wedges) {
    std::vector<Polygon> solid = boxFaces(bounds);
    for (const WedgePlane* p : {&w.front, &w.back, &w.left, &w.right})
      solid = clipSolid(solid, *p);
    triangulate(solid, w.triangles);
    w.sides_cross = sidesCross(w, c, reach);
    st.sides_cross += w.sides_cross;
    st.triangles += w.triangles.size() / 3;
  }
}

}  // namespace

std::vector<PenumbraWedge> buildPenumbraWedges(const TriangleMesh& mesh,
                                               const EdgeAdjacency& adjacency, const glm::dvec3& c,
                                               double r, const WedgeBounds& bounds,
                                               const WedgeOptions& options, WedgeStats* stats) {
  WedgeStats st;
  const std::vector<SilhouetteEdge> sil = silhouetteEdges(adjacency, trianglesFacing(mesh, c));
  st.silhouette_edges = sil.size();
  const ParallelToLight parallel{
      mesh, c, deterministicSinCos(degreesToRadians(options.parallel_degrees)).sin};
  const EdgeWelds welds = weldParallelEdges(mesh, sil, c, parallel, options, st);
  std::vector<PenumbraWedge> wedges;
  std::vector<std::pair<uint32_t, uint32_t>> ends;  // welded (from, to) per wedge
  edgeWedges(mesh, sil, c, r, welds, parallel, st, wedges, ends);
  std::vector<Joint> joints = pairJoints(ends);
  if (options.acute_wedges > 0)
    joints = chainAcuteVertices(joints, c, r, options, st, wedges, ends);
  st.joints = joints.size();
  const double reach = glm::length(bounds.hi - bounds.lo);
  const std::vector<bool> shared = buildSidePlanes(wedges, joints, c, reach, options, st);
  st.refused_joints = 0;
  if (!options.independent_sides) {  // there every end has its own plane by choice
    for (bool b : shared)
      st.refused_joints += !b;
  }
  if (options.fill_refused > 0 && !options.independent_sides && st.refused_joints > 0) {
    std::vector<Joint> chained;
    for (size_t j = 0; j < joints.size(); ++j) {
      if (shared[j]) {
        chained.push_back(joints[j]);
      } else {
        chainJoint(joints[j], options.fill_refused, c, r, st, wedges, ends, chained);
        ++st.filled_joints;
      }
    }
    joints = std::move(chained);
    st.joints = joints.size();
    buildSidePlanes(wedges, joints, c, reach, options, st);
  }
  cutSolids(wedges, bounds, c, reach, st);
  st.wedges = wedges.size();
  if (stats != nullptr) *stats = st;
  return wedges;
}

}  // namespace pipeline
