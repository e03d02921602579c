// Penumbra wedges (Akenine-Möller & Assarsson 2002, section 4.1), built on
// the CPU in double. One wedge per silhouette edge as seen from the light
// centre c (silhouettes.hpp's robust signed counts; an edge of count k gives k
// wedges), bounded by four planes whose normals point out of the wedge:
//   front through the edge and f = c - r n, back through the edge and
//   b = c + r n (n: the unit normal of the edge's shadow-volume quad, out of
//   the volume, so the front plane is the lit boundary and the back plane
//   the umbra's);
//   left and right side planes at the edge's ends. Where two silhouette edges
//   meet at a vertex (incoming paired with outgoing), they share one side
//   plane, spanned by the intersection line of their front planes and that
//   of their back planes (or, with paper_sides off, the plane through v and
//   c holding their averaged quad normals); an end with no partner, whose
//   lines are degenerate, or whose shared plane would be within 60 degrees
//   of parallel to an edge as the light sees it (a sharp turn of a zig-zag
//   silhouette, where it would make a fan of the wedge) gets its own plane
//   spanned by v - c and n.
// Each side plane carries the interpolation direction of eq. 2: the average
// of the quad normals of the edges sharing it, projected into the plane and
// normalised (shared, so the light intensity is C0 across the plane).
// Edges within `parallel_degrees` of the direction to the light are dropped
// (their planes are undefined) and counted; with connect_parallel their two
// ends become one (the one nearer the light), so the neighbouring edges are
// shortened or lengthened to meet there and the loop stays closed. The wedge's solid is the four
// half-spaces clipped to `bounds` (which must hold the eye, the light and the
// receivers, so every eye ray to a receiver point stays inside).
// Where a wedge's side planes cross beyond the edge (short edges on a concave
// silhouette; the paper's Figure 6 case), its neighbours would overlap past
// the crossing and leave unpaired -k streaks: both its joints then take the
// plane through the vertex and the light centre holding the averaged quad
// normal instead (such planes meet on the line c + t n, at the light). That
// replaces Figure 6's construction, whose exact shape the paper's text does
// not give; the front faces of the two wedges then meet only approximately
// along that plane (s is C0 only up to that). Wedges whose sides still cross
// are counted and cut short where they do.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/geometry/convex_solid.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/mesh/mesh.hpp"
#include "pipeline/scene/scene.hpp"

namespace pipeline {

struct PenumbraWedge {
  glm::dvec3 e0{0.0}, e1{0.0};  // the silhouette edge, from -> to as its volume quad
  glm::dvec3 quad_normal{0.0};  // unit, out of the shadow volume
  glm::dvec3 edge_dir{0.0};     // unit, e0 -> e1: the ray direction of eq. 3
  WedgePlane front, back, left, right;
  glm::dvec3 left_dir{0.0}, right_dir{0.0};  // eq. 2's directions, in the side planes
  bool left_shared = false, right_shared = false;
  bool sides_cross = false;
  std::vector<glm::dvec3> triangles;  // the solid's faces, CCW seen from outside, 3 per triangle
};

struct WedgeStats {
  size_t silhouette_edges = 0;  // distinct, before multiplicity
  size_t wedges = 0;
  size_t dropped_parallel = 0;  // edges nearly parallel to the light direction
  size_t joints = 0;            // vertices where an incoming wedge meets an outgoing one
  size_t connected = 0;         // wedges whose edge was moved to meet across a dropped one
  size_t shared_sides = 0;      // side planes shared by two wedges (counted once)
  size_t own_sides = 0;         // ends with a plane of their own
  size_t light_sides = 0;       // shared planes through the light centre (crossing fixed)
  size_t sides_cross = 0;       // wedges cut short where their side planes meet
  size_t acute_vertices = 0;    // joints that got extra wedges
  size_t extra_wedges = 0;
  // Joints whose shared side plane was refused (a sharp zig-zag turn or a
  // fold): each wedge ends on its own plane, which leaves a gap between
  // them on the turn's outer side and an overlap on its inner one.
  size_t refused_joints = 0;
  size_t filled_joints = 0;  // refused joints chained through extra wedges
  size_t triangles = 0;
};

struct WedgeOptions {
  double parallel_degrees = 1.0;
  bool independent_sides = false;  // every end its own plane (through v and c, holding n)
  bool connect_parallel = true;    // a dropped edge's neighbours meet at one of its ends
  bool paper_sides = true;         // the paper's shared planes first (else through the light)
  // Extra wedges at each joint whose interior angle, as the light sees it,
  // is below acute_degrees (0: none).
  int acute_wedges = 0;
  double acute_degrees = 60.0;
  // Extra wedges at each joint whose shared side plane was refused, so the
  // turn is shared in smaller steps (0: none; each end keeps its own plane).
  int fill_refused = 0;
};

std::vector<PenumbraWedge> buildPenumbraWedges(const TriangleMesh& mesh,
                                               const EdgeAdjacency& adjacency,
                                               const glm::dvec3& light_center, double light_radius,
                                               const WedgeBounds& bounds,
                                               const WedgeOptions& options, WedgeStats* stats);

// Eq. 2 and 3 at a point inside the wedge, in double (the tests' and the
// exact variant's yardstick): s_l = t_lb / (t_lf + t_lb) along left_dir,
// s_r likewise along right_dir, s = (t_r s_l + t_l s_r) / (t_r + t_l) with
// t_l, t_r along edge_dir; every t the distance to the plane along the ray
// (|plane distance / cos|). Clamped to [0, 1]; 1/2 where a sum is 0.
double wedgeLightIntensity(const PenumbraWedge& w, const glm::dvec3& p);

// Whether p is inside the wedge's four half-spaces (within eps).
bool insideWedge(const PenumbraWedge& w, const glm::dvec3& p, double eps = 0.0);

}  // namespace pipeline
