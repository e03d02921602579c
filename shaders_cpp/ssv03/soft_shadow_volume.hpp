// The fragment programs of the optimized soft shadow volume algorithm
// (Assarsson et al. 2003, sections 3 and 4.2-4.3), in float as a programmable
// GPU runs them. The edge program runs on one wedge half's back faces (or,
// without culling, its front faces, testing the half's planes itself): it
// reads the receiver's world position from the position texture, computes
// the edge's term (edge_coverage.hpp) analytically or through the paper's
// tables, and outputs it for the half's target, which the blend unit adds:
//   packed: the term a in [0, 1] (of the light's area) indexes the
//     1024-entry RGBA8 split table at round(1023 a) (nearest, texel
//     centres), whose digits a packed target accumulates with carries;
//   float: a itself, into an R32F target.
// A textured rect light's term is its emission beyond the edge instead of
// its area (textured_coverage.hpp, or the 4D table for `lut`).
// The resolve recombines V = 1 + (inner - outer) / max, clamped to [0, 1],
// the hard volumes from c having added max to the outer target for each
// face entering a volume in front of the receiver and to the inner target
// for each face leaving one; or, with the overlap approximation, each
// silhouette loop's covered share is merged into a running total.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/gpu_math.hpp"
#include "shaders_cpp/lanes.hpp"
#include "shaders_cpp/packing.hpp"
#include "shaders_cpp/ssv03/edge_coverage.hpp"
#include "shaders_cpp/ssv03/textured_coverage.hpp"

namespace shaders {

// The light as the program sees it (float constants).
struct SsvLight {
  bool rect = false;
  glm::vec3 center{0.0f};
  float radius = 0.0f;                 // sphere
  glm::vec3 u{1, 0, 0}, v{0, 1, 0};    // rect: unit axes
  float half_u = 0.0f, half_v = 0.0f;  // rect: half extents
};

// The paper's tables (coverage_tables.hpp), for the `lut` programs.
struct SsvTables {
  const raster::Texture* angle_cube = nullptr;  // atan2 as (angle + pi) / 2 pi, R16
  const raster::Texture* sector = nullptr;      // twice the minor sector's fraction
  raster::SamplerState angle_sampler{raster::Filter::Bilinear};  // or Nearest (no seam)
  raster::SamplerState bilinear{raster::Filter::Bilinear};
};

inline constexpr int kMaxHalfPlanes = 12;

// One wedge half's constants, in float.
struct SsvHalfConstants {
  glm::vec3 e0{0.0f}, e1{0.0f};
  std::array<glm::vec4, kMaxHalfPlanes> planes{};  // (n, d), n out of the half
  int plane_count = 0;
  bool test_inside = false;  // the program rejects receivers outside the planes
  bool inside(const glm::vec3& p) const {
    for (int i = 0; i < plane_count; ++i) {
      const glm::vec4& q = planes[i];
      if (q.x * p.x + q.y * p.y + q.z * p.z + q.w > 0.0f) return false;
    }
    return true;
  }
};

enum SsvCount {
  kSsvShaded = 0,     // fragments the program ran for
  kSsvInside = 1,     // ... whose receiver point is inside the half (float plane test)
  kSsvNonZero = 2,    // ... with a term above 0
  kSsvNonFinite = 3,  // ... whose term was not a number (a guard: replaced by 0)
  kSsvCounts = 4
};

struct SsvSettings {
  SsvLight light;
  bool lut = false;
  bool packed = true;
  const raster::Texture* positions = nullptr;  // world xyz, w = 1 on receivers, 0 elsewhere
  const raster::Texture* split = nullptr;      // 1024 x 1 RGBA8
  SsvTables tables;
  // A textured rect light: its emission (analytic) or 4D coverage table
  // (lut, a rectangle texture over coverage_tables.hpp's atlas).
  const EmissionGrid<float>* emission = nullptr;
  const raster::Texture* coverage4d = nullptr;
};

// The 4D table's lookup: p0 to the nearest lattice point picks the tile
// (computed, as a shader would), p1 bilinear inside it at texel centres, so
// no filter reaches a neighbouring tile; one texture load.
inline float coverage4DLookup(const raster::Texture& table, const raster::PrecisionModel& model,
                              const glm::vec2& p0, const glm::vec2& p1) {
  constexpr float half_span = 15.5f;  // (32 - 1) / 2: [-1, 1] to lattice [0, 31]
  const float i0 = std::clamp(std::nearbyint((p0.x + 1.0f) * half_span), 0.0f, 31.0f);
  const float j0 = std::clamp(std::nearbyint((p0.y + 1.0f) * half_span), 0.0f, 31.0f);
  const float x = i0 * 32.0f + 0.5f + std::clamp((p1.x + 1.0f) * half_span, 0.0f, 31.0f);
  const float y = j0 * 32.0f + 0.5f + std::clamp((p1.y + 1.0f) * half_span, 0.0f, 31.0f);
  return raster::sample(table, raster::SamplerState{raster::Filter::Bilinear}, model, x, y).r;
}

// The untextured term through the paper's tables, from the edge's projected
// ends: the two angles from the atan2 cube map (direction (x, y, 0)), the
// sector table at texel centres (s = (255 u + 1/2) / 256), less the
// triangle's share.
inline float lutTerm(const SsvTables& tables, const raster::PrecisionModel& model, bool rect,
                     const glm::vec2& p0, const glm::vec2& p1) {
  if ((p0.x == 0.0f && p0.y == 0.0f) || (p1.x == 0.0f && p1.y == 0.0f))
    return 0.0f;  // an end on the centre: the edge is radial, no area
  const float u0 =
      raster::sampleCube(*tables.angle_cube, tables.angle_sampler, model, glm::vec3(p0, 0.0f)).r;
  const float u1 =
      raster::sampleCube(*tables.angle_cube, tables.angle_sampler, model, glm::vec3(p1, 0.0f)).r;
  const float s0 = (u0 * 255.0f + 0.5f) / 256.0f, s1 = (u1 * 255.0f + 0.5f) / 256.0f;
  const float sector = 0.5f * raster::sample(*tables.sector, tables.bilinear, model, s0, s1).r;
  const float tri = std::fabs(cross2(p0, p1)) * (rect ? 0.125f : 0.159154943f);
  return std::clamp(sector - tri, 0.0f, 0.5f);
}

// The edge term in float, analytic or through the tables.
inline float ssvEdgeTerm(const SsvSettings& st, const raster::PrecisionModel& model,
                         const glm::vec3& p, const glm::vec3& e0, const glm::vec3& e1) {
  const SsvLight& l = st.light;
  const ProjectedEdge<float> e =
      l.rect ? projectToRectLight(p, l.center, l.u, l.v, l.half_u, l.half_v, e0, e1)
             : projectToSphereLight(p, l.center, l.radius, e0, e1);
  if (!e.visible) return 0.0f;
  if (st.emission != nullptr) {
    if (!st.lut) return texturedSquareBeyondFraction(*st.emission, e);
    return coverage4DLookup(*st.coverage4d, model, e.p0, e.p1);
  }
  if (!st.lut) {
    return l.rect ? squareBeyondFraction(e) : diskBeyondFraction(e, atan2Approx);
  }
  return lutTerm(st.tables, model, l.rect, e.p0, e.p1);
}

struct SsvEdgeProgram {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const SsvSettings* settings = nullptr;
  const SsvHalfConstants* half = nullptr;
  std::atomic<uint64_t>* counts = nullptr;  // kSsvCounts, this half's
  auto sampledTextures() const {
    return std::array{settings->positions, settings->split, settings->tables.angle_cube,
                      settings->tables.sector, settings->coverage4d};
  }

  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const SsvSettings& st = *settings;
    const glm::vec4 pos = st.positions->fetch(in.x, in.y);
    const glm::vec3 p(pos.x, pos.y, pos.z);
    const bool inside = half->inside(p);
    float a = 0.0f;
    if (pos.w != 0.0f && (inside || !half->test_inside))
      a = ssvEdgeTerm(st, *in.model, p, half->e0, half->e1);
    const bool finite = a >= 0.0f && a <= 1.0f;  // false for NaN
    if (!finite) a = 0.0f;
    if (counts != nullptr) {
      if (!finite) counts[kSsvNonFinite].fetch_add(1, std::memory_order_relaxed);
      counts[kSsvShaded].fetch_add(1, std::memory_order_relaxed);
      if (inside) counts[kSsvInside].fetch_add(1, std::memory_order_relaxed);
      if (a > 0.0f) counts[kSsvNonZero].fetch_add(1, std::memory_order_relaxed);
    }
    if (st.packed) {
      const int index = static_cast<int>(std::nearbyint(a * 1023.0f));
      out.color[0] = st.split->fetch(index, 0);
    } else {
      out.color[0] = glm::vec4(a, 0.0f, 0.0f, 0.0f);
    }
  }
};

// The value a target pair holds: packed, the carry-packed bytes decoded by
// the public packing (packing.hpp) over its maximum; float32 as it is.
struct SsvDecode {
  bool packed = true;
  CarryPacking packing;
  float max() const { return packed ? static_cast<float>(packing.maxValue()) : 1.0f; }
  float value(const glm::vec4& t) const { return packed ? packing.decode(t) : t.r; }
  // value() in either form of a program (lanes.hpp): CarryPacking::decode's
  // operations, channel by channel.
  template <class F>
  F value(const lanes::Vec4<F>& t) const {
    if (!packed) return t.x;
    const F channel[4] = {t.x, t.y, t.z, t.w};
    F v = lanes::broadcast<F>(0.0f);
    for (int i = packing.channels - 1; i >= 0; --i)
      v = v * static_cast<float>(1 << packing.data_bits) + lanes::nearbyint(channel[i] * 255.0f);
    return v;
  }
};

// V = clamp(1 + (inner - outer) / max, 0, 1), counting what the clamp
// changed: below 0 (overlapping occluders summed past black, the paper's
// additive approximation), above 1 (more light than unoccluded) and not
// finite.
enum SsvResolveCount {
  kSsvBelowZero = 0,
  kSsvAboveOne = 1,
  kSsvNotFinite = 2,
  kSsvResolveCounts = 3
};

struct SsvResolve {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* inner = nullptr;
  const raster::Texture* outer = nullptr;
  SsvDecode decode;
  std::atomic<uint64_t>* counts = nullptr;  // kSsvResolveCounts of them
  auto sampledTextures() const { return std::array{inner, outer}; }
  // One sample or a block row's eight lanes (raster/fragment_lanes.hpp), one body.
  template <class In, class Out>
  void operator()(const In& in, Out& out) const {
    using F = lanes::LaneOf<In>;
    const F a = decode.value(lanes::fetchAtPixel(*inner, in));
    const F s = decode.value(lanes::fetchAtPixel(*outer, in));
    const F v = lanes::broadcast<F>(1.0f) + (a - s) / decode.max();
    if (counts != nullptr) {
      lanes::countWhere(counts[kSsvNotFinite], in, lanes::notFinite(v));
      lanes::countWhere(counts[kSsvBelowZero], in, v < 0.0f);
      lanes::countWhere(counts[kSsvAboveOne], in, v > 1.0f);
    }
    const F c = lanes::clamp(v, 0.0f, 1.0f);
    lanes::writeColor(out, 0, lanes::Vec4<F>{c, c, c, c});
  }
};

// The overlap approximation (section 5.1): one loop's covered share
// c = clamp((outer - inner) / max, 0, 1) merged into the running total T as
// min(max(T, c) + min(T, c) / 2, 1). The paper's layout (`total` null): the
// loop in r/g of both targets, T in b/a of the inner one (Fixed16Pair); the
// pass writes the inner target's receiver pixels, r/g cleared and T in b/a,
// from a copy of it (elsewhere r/g are never read).
// Else T is an R32F texture and the output is T in red.
enum SsvMergeCount { kSsvLoopSaturated = 0, kSsvMergeCounts = 1 };

struct SsvMergeLoop {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* inner = nullptr;
  const raster::Texture* outer = nullptr;
  const raster::Texture* total = nullptr;  // R32F; null: inner's b/a
  SsvDecode decode;
  // Pixels where a loop channel of either target reached 255 (saturated:
  // counts lost), one per pixel.
  std::atomic<uint64_t>* counts = nullptr;  // kSsvMergeCounts of them
  auto sampledTextures() const { return std::array{inner, outer, total}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const glm::vec4 inner_texel = inner->fetch(in.x, in.y);
    const glm::vec4 outer_texel = outer->fetch(in.x, in.y);
    if (counts != nullptr && (saturated(inner_texel) || saturated(outer_texel)))
      counts[kSsvLoopSaturated].fetch_add(1, std::memory_order_relaxed);
    const float a = decode.value(inner_texel);
    const float s = decode.value(outer_texel);
    const float c = std::clamp((s - a) / decode.max(), 0.0f, 1.0f);
    const float t = total != nullptr ? total->fetch(in.x, in.y).r
                                     : Fixed16Pair::decode(inner_texel.b, inner_texel.a);
    const float merged = std::min(std::max(t, c) + 0.5f * std::min(t, c), 1.0f);
    if (total != nullptr) {
      out.color[0] = glm::vec4(merged, 0.0f, 0.0f, 0.0f);
    } else {
      const std::array<float, 2> ba = Fixed16Pair::encode(merged);
      out.color[0] = glm::vec4(0.0f, 0.0f, ba[0], ba[1]);
    }
  }

 private:
  bool saturated(const glm::vec4& texel) const {
    if (!decode.packed) return false;
    for (int i = 0; i < decode.packing.channels; ++i) {
      if (std::nearbyint(texel[i] * 255.0f) == 255.0f) return true;
    }
    return false;
  }
};

// V = 1 - T, T in red (R32F) or in b/a (Fixed16Pair, the paper's layout).
struct SsvOneMinusTotal {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* total = nullptr;
  bool in_ba = false;
  auto sampledTextures() const { return std::array{total}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const glm::vec4 texel = total->fetch(in.x, in.y);
    out.color[0] = glm::vec4(1.0f - (in_ba ? Fixed16Pair::decode(texel.b, texel.a) : texel.r));
  }
};

}  // namespace shaders
