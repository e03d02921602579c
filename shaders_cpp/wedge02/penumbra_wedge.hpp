// The fragment program of a penumbra wedge (Akenine-Möller & Assarsson 2002,
// section 4 and 4.2), in float as a programmable GPU would run it. Drawn on
// the wedge's front faces with depth LESS against the receivers, so a
// fragment exists only where the wedge starts in front of the receiver. Per
// fragment: the eye ray through the pixel centre, clipped by the wedge's
// four planes, gives the entry p_f and the exit p_b (a wedge holding the eye
// is drawn by its back faces and counts as entered through its front plane:
// the LI buffer's start takes the eye as lit); p is the receiver point
// (the pixel's depth, unprojected); p_i = p when p comes before p_b (p is
// inside the wedge), else p_b; the program outputs k (s(p_i) - s(p_f)),
// rounded to an integer for the R16_SINT light-intensity buffer (added by the
// blend unit). s on the front plane is 1 and on the back plane 0 without
// evaluation; on a side plane shared with the neighbouring wedge the
// neighbour adds the same s with the opposite sign, so with skip_shared the
// program uses 0 there instead of evaluating (section 5). Elsewhere s is
// eq. 2-3 with the per-wedge reciprocals precomputed, by default over its
// least common denominator (one division, as section 4.2 says the paper's
// program does), optionally through the smooth falloff s^2 (3 - 2 s)
// (Parker et al.).
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/lanes.hpp"

namespace shaders {

// One wedge's constants, in the program's scalar: float on the emulated GPU,
// double in the exact twin (wedge02_exact.hpp).
template <class T>
struct WedgeConstantsT {
  using V3 = glm::vec<3, T>;
  using V4 = glm::vec<4, T>;
  enum Plane { kFront = 0, kBack = 1, kLeft = 2, kRight = 3 };
  std::array<V4, 4> planes{};  // (n, d), n out of the wedge
  V3 left_dir{T(0)}, right_dir{T(0)}, edge_dir{T(0)};
  // 1 / dot(plane normal, direction): front and back along left_dir and
  // right_dir, left and right along edge_dir.
  T inv_front_left = 0, inv_back_left = 0, inv_front_right = 0, inv_back_right = 0;
  T inv_left_edge = 0, inv_right_edge = 0;
  bool left_shared = false, right_shared = false;
  // The eye is inside the wedge: drawn by its back faces, entered through
  // the front plane as far as the LI buffer's start is concerned.
  bool eye_inside = false;
  V4 quad{T(0)};  // the edge's shadow-volume quad plane, n out of the volume

  T distance(int plane, const V3& p) const {
    const V4& q = planes[plane];
    return q.x * p.x + q.y * p.y + q.z * p.z + q.w;
  }
  // The six distances of eq. 2 and 3 from p along the side directions and
  // the edge: tlf, tlb, trf, trb, tl, tr.
  std::array<T, 6> distances(const V3& p) const {
    return {std::fabs(distance(kFront, p) * inv_front_left),
            std::fabs(distance(kBack, p) * inv_back_left),
            std::fabs(distance(kFront, p) * inv_front_right),
            std::fabs(distance(kBack, p) * inv_back_right),
            std::fabs(distance(kLeft, p) * inv_left_edge),
            std::fabs(distance(kRight, p) * inv_right_edge)};
  }
  // Eq. 2 and 3 clamped to [0, 1]. single_division: the least common
  // denominator, s = (tr tlb (trf + trb) + tl trb (tlf + tlb)) / ((tr + tl)
  // (tlf + tlb) (trf + trb)); where that denominator is 0, subnormal or not
  // finite, and with three divisions always, sl = tlb / (tlf + tlb), sr = trb / (trf +
  // trb), s = (tr sl + tl sr) / (tr + tl), each 1/2 (the mean) where its
  // denominator is 0.
  T intensity(const V3& p, bool single_division = true) const {
    const auto [tlf, tlb, trf, trb, tl, tr] = distances(p);
    if (single_division) {
      const T left = tlf + tlb, right = trf + trb;
      const T den = (tr + tl) * left * right;
      if (std::isfinite(den) && den >= std::numeric_limits<T>::min())
        return std::clamp((tr * tlb * right + tl * trb * left) / den, T(0), T(1));
    }
    const T sl = tlf + tlb > T(0) ? tlb / (tlf + tlb) : T(0.5);
    const T sr = trf + trb > T(0) ? trb / (trf + trb) : T(0.5);
    const T s = tl + tr > T(0) ? (tr * sl + tl * sr) / (tr + tl) : T(0.5) * (sl + sr);
    return std::clamp(s, T(0), T(1));
  }
};
using WedgeConstants = WedgeConstantsT<float>;

struct WedgeProgramSettings {
  std::array<float, 16> inverse_vp{};  // column-major, window NDC -> world
  glm::vec3 eye{0.0f};
  int width = 0, height = 0;
  float k = 255.0f;
  bool smooth = false;
  bool skip_shared = true;
  bool relative = true;         // LI starts from the hard shadow; wedges add their difference
  bool single_division = true;  // eq. 3 over its least common denominator
};

// What the program did, per wedge (deterministic totals): eq. 3 evaluated,
// a front/back plane's constant used, a shared side plane skipped.
// a non-finite value replaced by 0 (none expected: a guard, counted).
enum WedgeCount {
  kEvaluated = 0,
  kPlaneConstant = 1,
  kSharedSkipped = 2,
  kNonFinite = 3,
  kWedgeCounts = 4
};

// How a wedge's value is formed (the program's settings, in its scalar).
template <class T>
struct WedgeRule {
  T k = T(255);
  bool smooth = false, skip_shared = true, relative = true;
  bool single_division = true;
  T falloff(T s) const { return smooth ? s * s * (T(3) - T(2) * s) : s; }
};

// s where the ray meets plane `plane` of the wedge, at point q.
template <class T>
T sOnPlane(const WedgeConstantsT<T>& w, const WedgeRule<T>& rule, int plane,
           const glm::vec<3, T>& q, std::array<uint32_t, kWedgeCounts>& n) {
  using W = WedgeConstantsT<T>;
  if (plane == W::kFront || plane == W::kBack) {
    ++n[kPlaneConstant];
    return plane == W::kFront ? T(1) : T(0);
  }
  const bool shared = plane == W::kLeft ? w.left_shared : w.right_shared;
  if (shared && rule.skip_shared) {
    ++n[kSharedSkipped];
    return T(0);
  }
  ++n[kEvaluated];
  return rule.falloff(w.intensity(q, rule.single_division));
}

// One wedge's addition to LI along the eye ray o + t dir (t = 1 on the far
// plane) that meets the receiver at p: k (s(p_i) - s(p_f)), and with
// `relative` +-k where the segment p_f..p_i crosses the edge's quad. The
// program's arithmetic in T: float as the GPU runs it, double in the twin.
template <class T>
T wedgeValue(const WedgeConstantsT<T>& wedge, const WedgeRule<T>& st, const glm::vec<3, T>& o,
             const glm::vec<3, T>& dir, const glm::vec<3, T>& p,
             std::array<uint32_t, kWedgeCounts>& n) {
  using W = WedgeConstantsT<T>;
  T t_in = T(0), t_out = T(3.0e38);
  int plane_in = -1, plane_out = -1;
  bool outside = false;
  for (int i = 0; i < 4; ++i) {
    const glm::vec<4, T>& q = wedge.planes[i];
    const T denom = q.x * dir.x + q.y * dir.y + q.z * dir.z;
    const T num = wedge.distance(i, o);
    if (denom < T(0)) {
      const T t = -num / denom;
      if (t > t_in || plane_in < 0) t_in = t, plane_in = i;
    } else if (denom > T(0)) {
      const T t = -num / denom;
      if (t < t_out) t_out = t, plane_out = i;
    } else if (num > T(0)) {
      outside = true;  // parallel to a plane, on its outer side
    }
  }
  const glm::vec<3, T> op = p - o;
  const T t_p = (op.x * dir.x + op.y * dir.y + op.z * dir.z) /
                (dir.x * dir.x + dir.y * dir.y + dir.z * dir.z);
  T value = T(0);
  if (wedge.eye_inside) {
    // The LI buffer's start (k, or the hard count) takes the eye as lit
    // by this edge, so the ray counts as entering through the front
    // plane: s_f = 1, and the eye's own s is not subtracted.
    t_in = T(0);
    plane_in = W::kFront;
    outside = false;
  }
  // t_out > 0: the ray's stretch inside the wedge lies ahead of the eye. A
  // wedge drawn on the GPU is only ever met ahead of it; the exact twin
  // intersects the whole line, so without this a wedge behind the eye
  // counted (the stress suite's casters above the light).
  if (!outside && plane_in >= 0 && t_in < t_out && t_in < t_p && t_out > T(0)) {
    const T s_f = sOnPlane(wedge, st, plane_in, o + t_in * dir, n);
    const bool p_inside = t_p < t_out || plane_out < 0;
    n[kEvaluated] += p_inside;
    const T s_i = p_inside ? st.falloff(wedge.intensity(p, st.single_division))
                           : sOnPlane(wedge, st, plane_out, o + t_out * dir, n);
    value = st.k * (s_i - s_f);
    if (st.relative) {
      // The hard volume already counted this edge's quad: +k where the
      // segment p_f..p_i enters the volume through it, -k where it leaves.
      const T t_i = t_p < t_out || plane_out < 0 ? t_p : t_out;
      const glm::vec<4, T>& quad = wedge.quad;
      const T qd = quad.x * dir.x + quad.y * dir.y + quad.z * dir.z;
      if (wedge.eye_inside) {
        // No entry on the lit side to start from: +k where p_i itself is
        // inside the volume (the hard count has this edge there).
        const glm::vec<3, T> pi = o + t_i * dir;
        const T side = quad.x * pi.x + quad.y * pi.y + quad.z * pi.z + quad.w;
        if (side < T(0)) value += st.k;
      } else if (qd != T(0)) {
        const T t_q = -(quad.x * o.x + quad.y * o.y + quad.z * o.z + quad.w) / qd;
        if (t_q > t_in && t_q < t_i) value += qd < T(0) ? st.k : -st.k;
      }
    }
  }
  return value;
}

template <bool kInteger>
struct PenumbraWedgeProgram {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const WedgeConstants* wedge = nullptr;
  std::atomic<uint64_t>* counts = nullptr;  // kWedgeCounts of them, this wedge's
  const WedgeProgramSettings* settings = nullptr;
  const raster::Texture* depth = nullptr;  // R32F copy of the prepass depth (window depth)
  auto sampledTextures() const { return std::array{depth}; }

  glm::vec3 unproject(float nx, float ny, float nz) const {
    const std::array<float, 16>& m = settings->inverse_vp;
    float c[4];
    for (int r = 0; r < 4; ++r)
      c[r] = m[r] * nx + m[4 + r] * ny + m[8 + r] * nz + m[12 + r];
    return {c[0] / c[3], c[1] / c[3], c[2] / c[3]};
  }

  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const WedgeProgramSettings& st = *settings;
    const float nx = (static_cast<float>(in.x) + 0.5f) / static_cast<float>(st.width) * 2.0f - 1.0f;
    const float ny =
        1.0f - (static_cast<float>(in.y) + 0.5f) / static_cast<float>(st.height) * 2.0f;
    const glm::vec3 o = st.eye;
    const glm::vec3 dir = unproject(nx, ny, 1.0f) - o;
    const float d = depth->fetch(in.x, in.y).r;
    const glm::vec3 p = unproject(nx, ny, 2.0f * d - 1.0f);
    std::array<uint32_t, kWedgeCounts> n{};
    const WedgeRule<float> rule{st.k, st.smooth, st.skip_shared, st.relative, st.single_division};
    float value = wedgeValue(*wedge, rule, o, dir, p, n);
    if (!std::isfinite(value)) {
      value = 0.0f;
      ++n[kNonFinite];
    }
    // Within R16_SINT's reach (the blend saturates or wraps from there),
    // so the conversion below is defined.
    value = std::clamp(value, -65536.0f, 65536.0f);
    if (counts != nullptr) {
      for (int i = 0; i < kWedgeCounts; ++i)
        if (n[i] != 0) counts[i].fetch_add(n[i], std::memory_order_relaxed);
    }
    if constexpr (kInteger) {
      out.icolor[0] = glm::ivec4(static_cast<int>(std::nearbyint(value)), 0, 0, 0);
    } else {
      out.color[0] = glm::vec4(value, 0.0f, 0.0f, 0.0f);
    }
  }
};

// V = clamp(LI, 0, k) / k from the light-intensity buffer (R16_SINT or R32F),
// counting what the clamp changed: LI below 0 (overlapping penumbrae summed
// past black, the paper's additive approximation), above k (lighter than
// unoccluded: a wedge that added light where none was taken) and not finite.
enum ResolveCount { kBelowZero = 0, kAboveK = 1, kNotFinite = 2, kResolveCounts = 3 };

struct LightIntensityResolve {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* source = nullptr;
  float k = 255.0f;
  std::atomic<uint64_t>* counts = nullptr;  // kResolveCounts of them
  auto sampledTextures() const { return std::array{source}; }
  // One sample or a block row's eight lanes (raster/fragment_lanes.hpp), one body.
  template <class In, class Out>
  void operator()(const In& in, Out& out) const {
    using F = lanes::LaneOf<In>;
    const F li = lanes::fetchRedAtPixel(*source, in);
    if (counts != nullptr) {
      lanes::countWhere(counts[kNotFinite], in, lanes::notFinite(li));
      lanes::countWhere(counts[kBelowZero], in, li < 0.0f);
      lanes::countWhere(counts[kAboveK], in, li > k);
    }
    const F v = lanes::clamp(li, 0.0f, k) / k;
    lanes::writeColor(out, 0, lanes::Vec4<F>{v, v, v, v});
  }
};

}  // namespace shaders
