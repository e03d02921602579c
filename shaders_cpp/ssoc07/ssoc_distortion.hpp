// ssoc07's arithmetic (Mo, Popescu & Wyman 2007), written once for the
// programs (float) and the exact twin (double): a distortion-map texel from a
// silhouette edge (section 3.2.1), one edge's penumbra intensity for a point
// (section 3.2.2: the maximal distortion d_max(p_z), I = 1 - d / d_max shaped
// by 3t^2 - 2t^3), and the chain of lookups through distorted points that
// tells the paper's three cases apart (sections 3.2.3 and 4). Coordinates are
// a cube face's normalized device coordinates (the image plane at view depth
// 1, x right, y up); depths are view depths along the face's axis (clip w).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "shaders_cpp/shadow_map.hpp"

namespace shaders {

// A window depth of a face's map as the view depth it stands for (GL's
// perspective, depth range [0, 1]): 2nf / (f + n - (2d - 1)(f - n)); the
// cleared 1 gives f.
template <class T>
T linearDepth(T window, T near, T far) {
  return T(2) * near * far / (far + near - (T(2) * window - T(1)) * (far - near));
}

// A silhouette edge as one cube face sees it: its ends in the face's NDC,
// their reciprocal view depths (1/z is linear along the projected edge) and
// the edge's unit image normal, pointing away from the occluder.
template <class T>
struct SsocEdge {
  glm::vec<2, T> a{}, b{};
  T inv_za = 0, inv_zb = 0;
  glm::vec<2, T> n{};
};

// The light's radius as the image plane sees it at NDC u across normal n.
// The paper's d_max takes the light for a disk of radius r in the image
// plane (exact on the axis, its narrow spot-light frustum); a sphere faces
// each point, and its disk, projected into the plane along the ray,
// reaches r / sqrt(1 - (n.u)^2 / (1 + |u|^2)) across n: up to sqrt(3) r at
// a cube face's corners. `oblique` = false keeps the paper's r.
template <class T>
T imageRadius(T radius, bool oblique, const glm::vec<2, T>& u, const glm::vec<2, T>& n) {
  if (!oblique) return radius;
  const T nu = n.x * u.x + n.y * u.y;
  return radius / std::sqrt(T(1) - nu * nu / (T(1) + u.x * u.x + u.y * u.y));
}

// One texel of a distortion map: the nearest point of the nearest silhouette
// (NDC), that edge's normal, z_near (the silhouette's depth there) and z_far
// (the depth just outside it, from the shadow map).
template <class T>
struct DistortionTexel {
  bool covered = false;
  glm::vec<2, T> q{}, n{};
  T z_near = 0, z_far = 0;
};

// The texel at NDC `u` of edge `e`'s region on one side of it (outer: the
// side `n` points to; inner: the occluder's side), or an uncovered texel
// when `u` lies on the other side, past the penumbra's widest half-width
// r (1/z_near - 1/z_far), or where the shadow map just outside (2 texels
// along n, `depth_outside(q + n * outside)` giving a view depth) is no
// farther than the silhouette (no depth discontinuity). `distance`
// receives |u - q|, the key by which the nearest region wins.
template <class T, class DepthOutside>
DistortionTexel<T> distortionTexel(const SsocEdge<T>& e, const glm::vec<2, T>& u, bool inner,
                                   T radius, bool oblique, T outside,
                                   const DepthOutside& depth_outside, T& distance) {
  const glm::vec<2, T> ab = e.b - e.a, au = u - e.a;
  const T len2 = ab.x * ab.x + ab.y * ab.y;
  const T t = len2 > T(0) ? std::clamp((au.x * ab.x + au.y * ab.y) / len2, T(0), T(1)) : T(0);
  const glm::vec<2, T> q(e.a.x + ab.x * t, e.a.y + ab.y * t);
  const glm::vec<2, T> qu = u - q;
  const T s = qu.x * e.n.x + qu.y * e.n.y;
  if (inner ? s > T(0) : s < T(0)) return {};
  const T inv_zn = e.inv_za + (e.inv_zb - e.inv_za) * t;
  const T z_near = T(1) / inv_zn;
  const T z_far = depth_outside(glm::vec<2, T>(q.x + e.n.x * outside, q.y + e.n.y * outside));
  if (!(z_far > z_near)) return {};
  distance = std::sqrt(qu.x * qu.x + qu.y * qu.y);
  if (distance > imageRadius(radius, oblique, u, e.n) * (inv_zn - T(1) / z_far)) return {};
  return {true, q, e.n, z_near, z_far};
}

// One edge's share of the light at a point of NDC `u` and view depth `p_z`:
// the paper's maximal distortion d_max (0 in front of the silhouette; its
// form (1/z_n - 1/p_z) / (1/z_n - 1/z_f) x d_f between; d_f past z_far),
// with d_f = 2 r (1/z_n - 1/z_f) the penumbra's whole width at z_far; the
// distortion d = d_max / 2 - s clamped to [0, d_max], s the signed distance
// from the silhouette along n (the penumbra is d_max wide, centred on it);
// the intensity 1 - d / d_max shaped by 3t^2 - 2t^3. A point d moves along n
// lands on the penumbra's outer edge, where the next lookup looks.
template <class T>
struct EdgePenumbra {
  T intensity = 1, distortion = 0;
};
template <class T>
EdgePenumbra<T> edgePenumbra(const DistortionTexel<T>& e, const glm::vec<2, T>& u, T p_z, T radius,
                             bool oblique) {
  if (!(p_z > e.z_near) || !(e.z_far > e.z_near)) return {};
  const T inv_n = T(1) / e.z_near, inv_f = T(1) / e.z_far;
  const T d_f = T(2) * imageRadius(radius, oblique, u, e.n) * (inv_n - inv_f);
  const T d_max = p_z >= e.z_far ? d_f : (inv_n - T(1) / p_z) / (inv_n - inv_f) * d_f;
  if (!(d_max > T(0))) return {};
  const T s = (u.x - e.q.x) * e.n.x + (u.y - e.q.y) * e.n.y;
  const T d = std::clamp(d_max * T(0.5) - s, T(0), d_max);
  const T t = T(1) - d / d_max;
  return {t * t * (T(3) - T(2) * t), d};
}

// How often each of the chain's outcomes happened, per fragment, packed
// 5 bits a field into an R32_UINT texel (at most 4 taps x 7 lookups = 28 a
// field): plain (a tap outside every region: the shadow-map test), same (the
// chain ended in a region already seen: the paper's case 1), one_relevant
// (a second penumbra with a disjoint depth range: case 2, the more relevant
// kept), multiplied (case 3), hidden (a distorted point still in the hard
// shadow with no new region: V = 0, the paper's "never distort enough"),
// limit (the chain ran its full length).
struct SsocCases {
  uint32_t plain = 0, same = 0, one_relevant = 0, multiplied = 0, hidden = 0, limit = 0;
  static constexpr int kBits = 5;
  uint32_t pack() const {
    return plain | same << 5 | one_relevant << 10 | multiplied << 15 | hidden << 20 | limit << 25;
  }
  static SsocCases unpack(uint32_t v) {
    const auto f = [&](int k) { return (v >> (5 * k)) & 31u; };
    return {f(0), f(1), f(2), f(3), f(4), f(5)};
  }
};

inline constexpr int kMaxSsocChain = 7;

// The chain's parameters: the light's radius (and imageRadius's rule), the relative bias of the
// depth tests at distorted points (lit iff p_z <= z_map (1 + bias)), the
// lookups after the first, and when two texels are the same region: normals
// within `same_cos`, silhouette points within `same_distance` (NDC) along
// the first's normal.
template <class T>
struct SsocChain {
  T radius = 0, bias = 0, same_cos = 0, same_distance = 0;
  int lookups = 1;
  bool oblique = false;
};

// Where a lookup lands: the face and texel, and the point p as that face
// sees it (NDC, view depth).
template <class T>
struct SsocLocation {
  int face = 0, i = 0, j = 0;
  glm::vec<2, T> p_ndc{};
  T p_z = 0;
};

// The cube around the light as ssoc07's lookups walk it: each face's
// view-projection (column-major, T-convertible entries) and the world
// direction of NDC (u, v), fwd + u right + v up. A point past a face's edge
// is looked up in the face its direction falls in (GL's cube-map rule).
template <class T, class Matrices>
struct SsocCube {
  Matrices matrix{};
  std::array<glm::vec<3, T>, 6> fwd{}, right{}, up{};
  int size = 0;

  glm::vec<2, T> texelNdc(int i, int j) const {
    const T k = T(2) / static_cast<T>(size);
    return {(static_cast<T>(i) + T(0.5)) * k - T(1), T(1) - (static_cast<T>(j) + T(0.5)) * k};
  }
  SsocLocation<T> locate(int face, const glm::vec<2, T>& u, const glm::vec<3, T>& p) const {
    int g = face;
    glm::vec<2, T> v = u;
    if (!(std::fabs(u.x) <= T(1) && std::fabs(u.y) <= T(1))) {
      const glm::vec<3, T> d(fwd[face].x + right[face].x * u.x + up[face].x * u.y,
                             fwd[face].y + right[face].y * u.x + up[face].y * u.y,
                             fwd[face].z + right[face].z * u.x + up[face].z * u.y);
      g = cubeFaceIndex(d);
      const auto& m = matrix[g];
      const auto row = [&](int r) { return T(m[r]) * d.x + T(m[4 + r]) * d.y + T(m[8 + r]) * d.z; };
      const T w = row(3);
      v = glm::vec<2, T>(row(0) / w, row(1) / w);
    }
    const CubeMapPoint<T> q = cubeFacePoint(matrix, size, g, p);
    const T n = static_cast<T>(size);
    SsocLocation<T> l;
    l.face = g;
    l.i = std::clamp(static_cast<int>(std::floor((v.x * T(0.5) + T(0.5)) * n)), 0, size - 1);
    l.j = std::clamp(static_cast<int>(std::floor((T(0.5) - v.y * T(0.5)) * n)), 0, size - 1);
    l.p_ndc = {q.ndc_x, q.ndc_y};
    l.p_z = q.w;
    return l;
  }
};

// A tap: the intensity of the light at world point p through the maps'
// texel (i, j) of face `face`, where p lies at NDC p_ndc and view depth p_z
// and the plain shadow-map test said `lit`. Maps provides, in T:
//   texel(inner, face, i, j) -> DistortionTexel<T>   (the inner or outer map)
//   viewDepth(face, i, j) -> T                       (the shadow map's texel, linearized)
//   locate(face, u, p) -> SsocLocation<T>            (where NDC u of `face` lies: face,
//                                                     texel, and p in that face)
template <class T, class Maps>
T ssocTap(const Maps& maps, const SsocChain<T>& c, const glm::vec<3, T>& p, int face, int i, int j,
          const glm::vec<2, T>& p_ndc, T p_z, bool lit, SsocCases& cases) {
  const DistortionTexel<T> first = maps.texel(!lit, face, i, j);
  if (!first.covered) {
    ++cases.plain;
    return lit ? T(1) : T(0);
  }
  struct Factor {
    DistortionTexel<T> e;
    int face;
    T p_z, v;
  };
  std::array<Factor, kMaxSsocChain + 1> factors{};
  int count = 0;
  EdgePenumbra<T> pen = edgePenumbra(first, p_ndc, p_z, c.radius, c.oblique);
  factors[count++] = {first, face, p_z, pen.intensity};
  const auto product = [&] {
    T v = T(1);
    for (int k = 0; k < count; ++k)
      v *= factors[k].v;
    return v;
  };
  const auto same = [&](const DistortionTexel<T>& e, int f) {
    for (int k = 0; k < count; ++k) {
      const DistortionTexel<T>& g = factors[k].e;
      if (factors[k].face != f) continue;
      const T cosine = e.n.x * g.n.x + e.n.y * g.n.y;
      const T along = (e.q.x - g.q.x) * g.n.x + (e.q.y - g.q.y) * g.n.y;
      if (cosine >= c.same_cos && std::fabs(along) <= c.same_distance) return true;
    }
    return false;
  };
  const auto distanceToRange = [](const DistortionTexel<T>& e, T z) {
    return std::max({e.z_near - z, z - e.z_far, T(0)});
  };
  DistortionTexel<T> cur = first;
  SsocLocation<T> at{face, i, j, p_ndc, p_z};
  for (int k = 0; k < c.lookups; ++k) {
    const glm::vec<2, T> u(at.p_ndc.x + cur.n.x * pen.distortion,
                           at.p_ndc.y + cur.n.y * pen.distortion);
    const SsocLocation<T> next = maps.locate(at.face, u, p);
    const bool next_lit = next.p_z <= maps.viewDepth(next.face, next.i, next.j) * (T(1) + c.bias);
    const DistortionTexel<T> e = maps.texel(!next_lit, next.face, next.i, next.j);
    if (!e.covered || same(e, next.face)) {
      if (!next_lit) {
        ++cases.hidden;
        return T(0);
      }
      ++cases.same;
      return product();
    }
    pen = edgePenumbra(e, next.p_ndc, next.p_z, c.radius, c.oblique);
    int disjoint = -1;
    for (int f = 0; f < count && disjoint < 0; ++f) {
      const DistortionTexel<T>& g = factors[f].e;
      if (factors[f].face == next.face && std::max(e.z_near, g.z_near) > std::min(e.z_far, g.z_far))
        disjoint = f;
    }
    if (disjoint >= 0) {
      ++cases.one_relevant;
      Factor& g = factors[disjoint];
      if (distanceToRange(e, next.p_z) < distanceToRange(g.e, g.p_z))
        g = {e, next.face, next.p_z, pen.intensity};
    } else {
      ++cases.multiplied;
      factors[count++] = {e, next.face, next.p_z, pen.intensity};
    }
    cur = e;
    at = next;
  }
  ++cases.limit;
  return product();
}

// V at world point p: its texel in the cube (GL's face rule), the plain
// shadow-map test per tap (hard-sm's rule: lit iff depth <= stored), and
// ssocTap at the nearest texel or at the four nearest, weighted bilinearly
// (the paper's prototype computed the intensity four times and filtered) as
// two lerps v + (w - v) t along x, then one along y: exact where the taps
// agree, so a neighbourhood lit (or shadowed) throughout gives exactly 1 (or
// 0), where the weighted sum of four gave 1 - 2^-24 (the stress suite's
// invariant, StressInvariants.NoCasterMeansVIsOneEverywhere).
// Maps adds to ssocTap's: `cube` (an SsocCube) and windowDepth(face, i, j).
template <class T, class Maps>
T ssocVisibility(const Maps& maps, const SsocChain<T>& c, bool bilinear,
                 const glm::vec<3, T>& light, const glm::vec<3, T>& p, SsocCases& cases) {
  const int size = maps.cube.size;
  const CubeMapPoint<T> m = cubeMapPoint(maps.cube.matrix, size, light, p);
  const glm::vec<2, T> ndc(m.ndc_x, m.ndc_y);
  const auto tap = [&](int i, int j) {
    i = std::clamp(i, 0, size - 1);
    j = std::clamp(j, 0, size - 1);
    const bool lit = m.depth <= maps.windowDepth(m.face, i, j);
    return ssocTap(maps, c, p, m.face, i, j, ndc, m.w, lit, cases);
  };
  if (!bilinear) return tap(static_cast<int>(std::floor(m.x)), static_cast<int>(std::floor(m.y)));
  const T fx = m.x - T(0.5), fy = m.y - T(0.5);
  const T x0 = std::floor(fx), y0 = std::floor(fy);
  const T a = fx - x0, b = fy - y0;
  const int i = static_cast<int>(x0), j = static_cast<int>(y0);
  const T v00 = tap(i, j), v10 = tap(i + 1, j), v01 = tap(i, j + 1), v11 = tap(i + 1, j + 1);
  const T row0 = v00 + (v10 - v00) * a, row1 = v01 + (v11 - v01) * a;
  return row0 + (row1 - row0) * b;
}

}  // namespace shaders
