// Which light samples a silhouette edge covers as seen from a receiver point
// P (depth-complexity sampling, Forest, Barthe & Paulin 2008), in the
// arithmetic of T (float in the fragment program, double in the exact twin):
//   the light's frame seen from P: origin the light centre c, the axes t
//     and b of the sample pattern (a rect light's own axes; a sphere light's
//     disk facing P, Duff et al.'s frame of (P - c) / |P - c|), the plane's
//     normal towards P, and the scale to unit coordinates (the square
//     [-1, 1]^2 of the rect's half extents, or the unit disk of the radius);
//   the edge clipped to the slab between the light plane (h = 0) and P's
//     parallel plane (h = h_P; kept to h_P - h >= h_P 2^-20, beyond which
//     a point projects farther than 2^20 times its offset), since only
//     that part can lie between P and a light point;
//   its ends projected from P onto the light plane, in unit coordinates
//     (X h_P - P h_X) / (h_P - h_X) over the scale;
//   sample s is covered when the path from c (the origin) to s crosses the
//     projected segment AB: s and the origin strictly on opposite sides of
//     the line AB, and s strictly inside the sector of the rays through A
//     and B.
// Crossing the projection of edge a -> b from its right to its left (seen
// from P) adds W = sum over the edge's triangles that do not face P of
// (-1 if the triangle runs a -> b, else +1) to the sample's depth
// complexity, so a covered sample's counter changes by W when the origin
// lies right of A -> B (as P sees it) and by -W when it lies left (edgeSign).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace shaders {

inline constexpr int kDcsMaxSamples = 128;
inline constexpr int kDcsMaxFaces = 4;  // triangles on one edge the program tests

// Bit k: sample k (128 bits, the four channels of one RGBA32F texel).
using SampleMask = std::array<uint32_t, 4>;
inline bool anySample(const SampleMask& m) {
  return (m[0] | m[1] | m[2] | m[3]) != 0u;
}
inline void setSample(SampleMask& m, int k) {
  m[static_cast<size_t>(k >> 5)] |= 1u << (k & 31);
}
inline bool hasSample(const SampleMask& m, int k) {
  return ((m[static_cast<size_t>(k >> 5)] >> (k & 31)) & 1u) != 0u;
}
// A mask stored in an RGBA32F texel bit for bit (NV_gpu_program4's
// floatBitsToUint / uintBitsToFloat): texels are fetched, never filtered.
inline glm::vec4 maskToTexel(const SampleMask& m) {
  return {std::bit_cast<float>(m[0]), std::bit_cast<float>(m[1]), std::bit_cast<float>(m[2]),
          std::bit_cast<float>(m[3])};
}
inline SampleMask texelToMask(const glm::vec4& t) {
  return {std::bit_cast<uint32_t>(t.x), std::bit_cast<uint32_t>(t.y), std::bit_cast<uint32_t>(t.z),
          std::bit_cast<uint32_t>(t.w)};
}

// A sample coordinate stored as one byte (the slides' 8 samples per RGBA32F
// texel): byte b in [0, 255] reads as b (2 / 255) - 1 in float, the same
// expression wherever a byte position is read back.
inline float byteCoordinate(uint32_t b) {
  return static_cast<float>(b) * (2.0f / 255.0f) - 1.0f;
}
inline uint32_t coordinateByte(double q) {
  return static_cast<uint32_t>(std::clamp(std::nearbyint((q + 1.0) * 127.5), 0.0, 255.0));
}

template <class T>
struct DcsLightT {
  bool rect = false;
  glm::vec<3, T> center{0};
  glm::vec<3, T> u{1, 0, 0}, v{0, 1, 0};  // rect: unit axes
  T half_u = 0, half_v = 0;               // rect
  T radius = 0;                           // sphere
};

template <class T>
struct DcsFrameT {
  glm::vec<3, T> t{0}, b{0};   // the light's axes (the sample pattern's)
  glm::vec<3, T> n{0};         // the light plane's unit normal, towards P
  T scale_t = 1, scale_b = 1;  // world to unit coordinates
  int orientation = 1;         // +1 when t x b points towards P (P sees the axes unmirrored)
};

// Duff et al. 2017's frame of unit n (light_samples.hpp's orthonormalFrame).
template <class T>
void dcsOrthonormalFrame(const glm::vec<3, T>& n, glm::vec<3, T>& t, glm::vec<3, T>& b) {
  const T sign = n.z >= T(0) ? T(1) : T(-1);
  const T a = T(-1) / (sign + n.z);
  const T c = n.x * n.y * a;
  t = {T(1) + sign * n.x * n.x * a, sign * c, -sign * n.x};
  b = {c, sign + n.y * n.y * a, -n.y};
}

template <class T>
T dcsDot(const glm::vec<3, T>& a, const glm::vec<3, T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class T>
glm::vec<3, T> dcsCross3(const glm::vec<3, T>& a, const glm::vec<3, T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <class T>
DcsFrameT<T> dcsFrame(const DcsLightT<T>& l, const glm::vec<3, T>& p) {
  DcsFrameT<T> f;
  const glm::vec<3, T> d = p - l.center;
  if (l.rect) {
    f.t = l.u;
    f.b = l.v;
    f.n = dcsCross3(l.u, l.v);
    if (dcsDot(f.n, d) < T(0)) f.n = -f.n;
    f.scale_t = T(1) / l.half_u;
    f.scale_b = T(1) / l.half_v;
  } else {
    const T len = std::sqrt(dcsDot(d, d));
    f.n = len > T(0) ? d / len : glm::vec<3, T>(0, 1, 0);
    dcsOrthonormalFrame(f.n, f.t, f.b);
    f.scale_t = f.scale_b = T(1) / l.radius;
  }
  f.orientation = dcsDot(dcsCross3(f.t, f.b), f.n) > T(0) ? 1 : -1;
  return f;
}

template <class T>
struct DcsEdge2D {
  glm::vec<2, T> a{0}, b{0};  // projected ends, unit coordinates, c at the origin
  bool visible = false;       // some part of the edge lies between P and the light plane
};

template <class T>
T dcsCross(const glm::vec<2, T>& a, const glm::vec<2, T>& b) {
  return a.x * b.y - a.y * b.x;
}

template <class T>
DcsEdge2D<T> projectEdgeFrom(const DcsLightT<T>& l, const DcsFrameT<T>& f, const glm::vec<3, T>& p,
                             const glm::vec<3, T>& e0, const glm::vec<3, T>& e1) {
  DcsEdge2D<T> out;
  const T hp = dcsDot(f.n, p - l.center);
  if (!(hp > T(0))) return out;  // P on the light plane or behind it
  const T top = hp - hp * T(1.0 / 1048576.0);
  T h0 = dcsDot(f.n, e0 - l.center), h1 = dcsDot(f.n, e1 - l.center);
  glm::vec<3, T> x0 = e0, x1 = e1;
  // Clip to 0 <= h <= top, one end at a time.
  for (const T bound : {T(0), top}) {
    const bool below = bound == T(0);
    const bool out0 = below ? h0 < bound : h0 > bound, out1 = below ? h1 < bound : h1 > bound;
    if (out0 && out1) return out;
    if (out0 || out1) {
      const T s = (bound - h0) / (h1 - h0);
      const glm::vec<3, T> x = x0 + (x1 - x0) * s;
      if (out0) {
        x0 = x, h0 = bound;
      } else {
        x1 = x, h1 = bound;
      }
    }
  }
  const glm::vec<2, T> p2(dcsDot(f.t, p - l.center), dcsDot(f.b, p - l.center));
  auto project = [&](const glm::vec<3, T>& x, T h) {
    const glm::vec<2, T> x2(dcsDot(f.t, x - l.center), dcsDot(f.b, x - l.center));
    const glm::vec<2, T> q = (x2 * hp - p2 * h) / (hp - h);
    return glm::vec<2, T>(q.x * f.scale_t, q.y * f.scale_b);
  };
  out.a = project(x0, h0);
  out.b = project(x1, h1);
  out.visible = !(out.a.x == out.b.x && out.a.y == out.b.y);
  return out;
}

// +1 when the origin (c) lies strictly right of A -> B as P sees it, -1
// strictly left, 0 on the line (the unit coordinates are mirrored for P
// when the frame's orientation is -1).
template <class T>
int edgeSign(const DcsFrameT<T>& f, const DcsEdge2D<T>& e) {
  const T side = dcsCross(e.b - e.a, -e.a);
  return side < T(0) ? f.orientation : side > T(0) ? -f.orientation : 0;
}

// Whether the path from the origin to s crosses segment AB (strict on every side).
template <class T>
bool coversSample(const DcsEdge2D<T>& e, const glm::vec<2, T>& s) {
  const glm::vec<2, T> ab = e.b - e.a;
  const T origin_side = dcsCross(ab, -e.a), sample_side = dcsCross(ab, s - e.a);
  if (!(origin_side < T(0) && sample_side > T(0)) && !(origin_side > T(0) && sample_side < T(0)))
    return false;
  // The sector from ray A to ray B runs counter-clockwise when cross(A, B) > 0,
  // which is origin_side (= cross(B - A, -A)): the same rounded value decides
  // both, so the two tests cannot disagree on a line through c's rounding.
  const T turn = origin_side;
  const T from_a = dcsCross(e.a, s), to_b = dcsCross(s, e.b);
  return turn > T(0) ? (from_a > T(0) && to_b > T(0)) : (from_a < T(0) && to_b < T(0));
}

// W: the signed count of the edge's triangles that do not face P. Each face
// is its plane (n, d) (n . x + d > 0: the triangle faces x) and whether it
// runs the edge a -> b.
template <class T>
struct DcsEdgeFaces {
  std::array<glm::vec<4, T>, kDcsMaxFaces> planes{};
  std::array<bool, kDcsMaxFaces> forward{};
  int count = 0;
  int weight(const glm::vec<3, T>& p) const {
    int w = 0;
    for (int i = 0; i < count; ++i) {
      const glm::vec<4, T>& q = planes[static_cast<size_t>(i)];
      if (!(q.x * p.x + q.y * p.y + q.z * p.z + q.w > T(0)))
        w += forward[static_cast<size_t>(i)] ? -1 : 1;
    }
    return w;
  }
};

}  // namespace shaders
