// The fragment programs of depth-complexity sampling (Forest, Barthe &
// Paulin 2008), in float as a G80-class GPU runs them. Every pixel keeps
// one depth-complexity counter per light sample, packed FloatCounters-wise
// (packing.hpp) several to a float32 channel of up to 8 RGBA32F targets
// (sample k in target k / (4 n), channel (k / n) mod 4, counter k mod n):
//   DcsInit: every counter starts at the stencil's count of hard volumes
//     from the light centre, in one multiply (the slides' 266305 program);
//   DcsEdgeProgram: on one half-wedge's fragments, the edge's covered
//     samples (edge_samples.hpp; tested one by one, or `discrete` through
//     the slides' two tables) each get W or -W, blended additively;
//   DcsVisibility: V = 1 - (1/N) sum_i Sat(D_i), the counters decoded.
// Semi-opaque casters (the slides' "D sums the occluders' opaqueness"):
// each caster's opacity is a whole number q of units of 1 / levels, its
// volumes and edges count q instead of 1, and Sat(D) = min(D, levels) /
// levels; with every caster opaque, levels = 1 and Sat(D) = [D > 0].
// The sample pattern is a texture (the slides' 8 positions of 1 byte per
// coordinate in one RGBA32F texel, or exact floats 2 to a texel); a pixel's
// decorrelation multiplies the projected edge by a 2x2 orthogonal matrix
// from a repeating tile (a rotation for disks, a symmetry of the square for
// rects), so the tables stay those of the one base pattern.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/dcs08/edge_samples.hpp"
#include "shaders_cpp/packing.hpp"

namespace shaders {

inline constexpr int kDcsMaxTargets = 8;

// The slides' discrete coverage tables (dcs_tables.hpp builds them).
struct DcsTables {
  // Faces of sector x sector texels: the samples strictly left of the ray
  // from the origin along (r.x, r.y) of the texel's direction r, fetched
  // nearest with r = (v.x, v.y, 0).
  const raster::Texture* sector = nullptr;
  // line x line texels over q in [-range, range]^2: the samples s with
  // s . q > q . q (beyond the line through q perpendicular to q).
  const raster::Texture* line = nullptr;
  float line_range = 1.0f;
};

struct DcsSettings {
  DcsLightT<float> light;
  FloatCounters layout;
  int samples = 16;
  int targets = 1;  // bound counter targets
  bool byte_positions = true;
  bool discrete = true;
  const raster::Texture* positions = nullptr;      // receivers' world xyz, w = 1 (RGBA32F)
  const raster::Texture* sample_points = nullptr;  // RGBA32F: bytes 8 a texel, or floats 2
  const raster::Texture* transforms = nullptr;     // RGBA32F tile of (m00, m01, m10, m11), or null
  int tile = 1;
  DcsTables tables;
  // A textured rect light's emission density (R32F, columns x rows over
  // [-1, 1]^2, row 0 at t = -1), fetched nearest at each sample; or null.
  const raster::Texture* emission = nullptr;
  int opacity_levels = 1;  // units of opacity a counter saturates at
};

// Sat(D) in units: a counter's value clamped to [0, levels] (a borrow below
// zero reads as no occluder, as D > 0 does).
inline int saturatedUnits(float counter, int levels) {
  if (!(counter > 0.0f)) return 0;
  return counter >= static_cast<float>(levels) ? levels : static_cast<int>(counter);
}

// Sample k's point at a pixel of decorrelation m: M^T p.
inline glm::vec2 pixelSamplePoint(const glm::vec4& m, const glm::vec2& p) {
  return {m.x * p.x + m.z * p.y, m.y * p.x + m.w * p.y};
}

// The base pattern's unit coordinates as the program reads them.
inline void loadSamplePoints(const DcsSettings& s, std::array<glm::vec2, kDcsMaxSamples>& out) {
  if (s.byte_positions) {
    for (int k = 0; k < s.samples; k += 8) {
      const glm::vec4 texel = s.sample_points->fetch(k / 8, 0);
      for (int c = 0; c < 4 && k + 2 * c < s.samples; ++c) {
        const uint32_t bits = std::bit_cast<uint32_t>(texel[c]);
        const auto first = static_cast<size_t>(k) + 2 * static_cast<size_t>(c);
        out[first] = {byteCoordinate(bits & 255u), byteCoordinate((bits >> 8) & 255u)};
        if (k + 2 * c + 1 < s.samples)
          out[first + 1] = {byteCoordinate((bits >> 16) & 255u), byteCoordinate(bits >> 24)};
      }
    }
    return;
  }
  for (int k = 0; k < s.samples; k += 2) {
    const glm::vec4 texel = s.sample_points->fetch(k / 2, 0);
    out[static_cast<size_t>(k)] = {texel.x, texel.y};
    if (k + 1 < s.samples) out[static_cast<size_t>(k) + 1] = {texel.z, texel.w};
  }
}

enum DcsCount {
  kDcsShaded = 0,   // fragments the program ran for
  kDcsOutside = 1,  // ... rejected by the half's planes (unculled halves)
  kDcsSilent = 2,   // ... where no triangle of the edge counts (W = 0)
  kDcsNoCover = 3,  // ... whose edge covers no sample: nothing written
  kDcsWritten = 4,  // ... that changed some counter
  kDcsCounts = 5
};

struct DcsEdgeConstants {
  glm::vec3 e0{0.0f}, e1{0.0f};  // a -> b of the faces' `forward`
  DcsEdgeFaces<float> faces;
  std::array<glm::vec4, 12> planes{};  // the half's, n out of it
  int plane_count = 0;
  int opacity = 1;  // the edge's caster's units of opacity (W counts it this many times)
  bool test_inside = false;
  bool inside(const glm::vec3& p) const {
    for (int i = 0; i < plane_count; ++i) {
      const glm::vec4& q = planes[static_cast<size_t>(i)];
      if (q.x * p.x + q.y * p.y + q.z * p.z + q.w > 0.0f) return false;
    }
    return true;
  }
};

// The covered samples through the tables: the sector between rays A and B
// (left of the first, not left of the second) within the far side of AB.
inline SampleMask discreteCover(const DcsTables& t, const raster::PrecisionModel& model,
                                const DcsEdge2D<float>& e) {
  const raster::SamplerState nearest{};
  auto left = [&](const glm::vec2& v) {
    return texelToMask(raster::sampleCube(*t.sector, nearest, model, glm::vec3(v, 0.0f)));
  };
  const glm::vec2 ab = e.b - e.a;
  const float len2 = ab.x * ab.x + ab.y * ab.y;
  const float s = -(e.a.x * ab.x + e.a.y * ab.y) / len2;
  const glm::vec2 q = e.a + ab * s;
  const float r2 = t.line_range * t.line_range;
  if (!(q.x * q.x + q.y * q.y < r2) || std::fabs(q.x) >= t.line_range ||
      std::fabs(q.y) >= t.line_range)
    return {};
  const SampleMask beyond =
      texelToMask(raster::sample(*t.line, nearest, model, (q.x / t.line_range + 1.0f) * 0.5f,
                                 (q.y / t.line_range + 1.0f) * 0.5f));
  const bool ccw = dcsCross(ab, -e.a) > 0.0f;  // coversSample's and edgeSign's value
  const SampleMask la = left(e.a), lb = left(e.b);
  SampleMask m{};
  for (size_t i = 0; i < 4; ++i)
    m[i] = (ccw ? la[i] & ~lb[i] : lb[i] & ~la[i]) & beyond[i];
  return m;
}

inline SampleMask naiveCover(const DcsEdge2D<float>& e,
                             const std::array<glm::vec2, kDcsMaxSamples>& points, int n) {
  SampleMask m{};
  for (int k = 0; k < n; ++k)
    if (coversSample(e, points[static_cast<size_t>(k)])) setSample(m, k);
  return m;
}

struct DcsEdgeProgram {
  static constexpr raster::FragmentTraits traits{.color_targets = kDcsMaxTargets};
  const DcsSettings* settings = nullptr;
  const DcsEdgeConstants* edge = nullptr;
  std::atomic<uint64_t>* counts = nullptr;  // kDcsCounts
  std::array<const raster::Texture*, 5> sampledTextures() const {
    return {settings->positions, settings->sample_points, settings->transforms,
            settings->discrete ? settings->tables.sector : nullptr,
            settings->discrete ? settings->tables.line : nullptr};
  }
  void operator()(const raster::FragmentInput<0>& in,
                  raster::FragmentOutput<kDcsMaxTargets>& out) const {
    counts[kDcsShaded].fetch_add(1, std::memory_order_relaxed);
    const DcsSettings& s = *settings;
    const glm::vec4 pw = s.positions->fetch(in.x, in.y);
    const glm::vec3 p(pw);
    if (pw.w == 0.0f) return;
    if (edge->test_inside && !edge->inside(p)) {
      counts[kDcsOutside].fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const int w = edge->faces.weight(p);
    if (w == 0) {
      counts[kDcsSilent].fetch_add(1, std::memory_order_relaxed);
      return;
    }
    const DcsFrameT<float> frame = dcsFrame(s.light, p);
    DcsEdge2D<float> e = projectEdgeFrom(s.light, frame, p, edge->e0, edge->e1);
    const int side = edgeSign(frame, e);
    if (!e.visible || side == 0) {
      counts[kDcsNoCover].fetch_add(1, std::memory_order_relaxed);
      return;
    }
    if (s.transforms != nullptr) {
      const glm::vec4 m = s.transforms->fetch(in.x % s.tile, in.y % s.tile);
      e.a = {m.x * e.a.x + m.y * e.a.y, m.z * e.a.x + m.w * e.a.y};
      e.b = {m.x * e.b.x + m.y * e.b.y, m.z * e.b.x + m.w * e.b.y};
    }
    SampleMask mask{};
    if (s.discrete) {
      mask = discreteCover(s.tables, *in.model, e);
    } else {
      std::array<glm::vec2, kDcsMaxSamples> points;
      loadSamplePoints(s, points);
      mask = naiveCover(e, points, s.samples);
    }
    if (!anySample(mask)) {
      counts[kDcsNoCover].fetch_add(1, std::memory_order_relaxed);
      return;
    }
    counts[kDcsWritten].fetch_add(1, std::memory_order_relaxed);
    const float sign = static_cast<float>(side * w * edge->opacity);
    const int n = s.layout.per_channel;
    for (int t = 0; t < s.targets; ++t) {
      for (int c = 0; c < 4; ++c) {
        const int first = (4 * t + c) * n;
        uint32_t bits = 0;
        for (int i = 0; i < n && first + i < s.samples; ++i)
          bits |= static_cast<uint32_t>(hasSample(mask, first + i)) << i;
        out.color[static_cast<size_t>(t)][c] = sign * s.layout.increment(bits);
      }
    }
  }
};

// The receivers' world positions lifted off their surface towards the eye,
// along the eye ray, by lift times the point's largest coordinate magnitude
// (at least 1): a point exactly on a caster's triangle sits on that
// triangle's own edges' planes, where W and the projection are undecided,
// and on the volume sides through the terminator; lifted, the samples
// behind its own surface count the caster, as a ray leaving the surface
// finds it, and since the lifted point stays on the pixel's eye ray its
// depth is where the stencil counts the volumes (LiftedDepth).
struct LiftedWorldPosition {
  static constexpr raster::FragmentTraits traits{.varyings = 3, .color_targets = 1};
  glm::vec3 eye{0.0f};
  float lift = 0.0f;
  void operator()(const raster::FragmentInput<3>& in, raster::FragmentOutput<1>& out) const {
    const glm::vec3 p(in.varyings[0], in.varyings[1], in.varyings[2]);
    const glm::vec3 d = eye - p;
    const float len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    const float scale = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z), 1.0f});
    out.color[0] = glm::vec4(len > 0.0f ? p + d * (lift * scale / len) : p, 1.0f);
  }
};

// The window depth of the lifted receiver points (GL's depth range [0, 1]),
// written into a depth buffer of their own so that the hard volumes count
// at the lifted point as the edges do (the prepass depth lies on the
// caster's own triangle, where a volume's side through the terminator
// passes); discarded off the receivers.
struct LiftedDepth {
  static constexpr raster::FragmentTraits traits{.writes_depth = true, .may_discard = true};
  const raster::Texture* positions = nullptr;
  std::array<float, 16> view_projection{};  // column-major
  std::array<const raster::Texture*, 1> sampledTextures() const { return {positions}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<0>& out) const {
    const glm::vec4 p = positions->fetch(in.x, in.y);
    if (p.w == 0.0f) {
      out.discard = true;
      return;
    }
    const std::array<float, 16>& m = view_projection;
    const float z = ((m[2] * p.x + m[6] * p.y) + m[10] * p.z) + m[14];
    const float w = ((m[3] * p.x + m[7] * p.y) + m[11] * p.z) + m[15];
    out.depth = std::clamp(0.5f * (z / w) + 0.5f, 0.0f, 1.0f);
  }
};

// Every counter of every target at the stencil's count: k * sum base^i.
struct DcsInit {
  static constexpr raster::FragmentTraits traits{.color_targets = kDcsMaxTargets};
  const raster::Texture* stencil = nullptr;  // Texture::stencil2D
  FloatCounters layout;
  int targets = 1;
  std::array<const raster::Texture*, 1> sampledTextures() const { return {stencil}; }
  void operator()(const raster::FragmentInput<0>& in,
                  raster::FragmentOutput<kDcsMaxTargets>& out) const {
    const float v = layout.initial(stencil->fetch(in.x, in.y).r);
    for (int t = 0; t < targets; ++t)
      out.color[static_cast<size_t>(t)] = glm::vec4(v);
  }
};

// A point light's V over semi-opaque casters, per receiver: 1 - min(the
// stencil's count of opacity units, levels) / levels, one division.
struct DcsPointVisibility {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* stencil = nullptr;  // Texture::stencil2D
  int levels = 1;
  std::array<const raster::Texture*, 1> sampledTextures() const { return {stencil}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const int units = saturatedUnits(stencil->fetch(in.x, in.y).r, levels);
    out.color[0] = glm::vec4(static_cast<float>(levels - units) / static_cast<float>(levels), 0.0f,
                             0.0f, 1.0f);
  }
};

enum DcsResolveCount {
  kDcsNegativeChannels = 0,  // channels below 0: a borrow the counters show
  kDcsInexactChannels = 1,   // channels at or past 2^24: integers may have been lost
  kDcsDarkPixels = 2,        // textured light: no sample of the pixel on an emitting texel
  kDcsResolveCounts = 3
};

// Sat(D_i) in units for every sample of pixel (x, y) from the counter
// targets, and their sum; a non-null `counts` counts the channels below
// zero and at or past 2^24 (kDcsResolveCounts).
inline int decodeOccludedUnits(const DcsSettings& s,
                               const std::array<const raster::Texture*, kDcsMaxTargets>& counters,
                               int x, int y, std::array<int, kDcsMaxSamples>& occluded,
                               std::atomic<uint64_t>* counts) {
  const int n = s.layout.per_channel;
  int units = 0;
  for (int t = 0; t < s.targets; ++t) {
    const glm::vec4 texel = counters[static_cast<size_t>(t)]->fetch(x, y);
    for (int c = 0; c < 4; ++c) {
      const int first = (4 * t + c) * n;
      if (first >= s.samples) break;
      if (counts != nullptr && texel[c] < 0.0f)
        counts[kDcsNegativeChannels].fetch_add(1, std::memory_order_relaxed);
      if (counts != nullptr && std::fabs(texel[c]) >= 16777216.0f)
        counts[kDcsInexactChannels].fetch_add(1, std::memory_order_relaxed);
      for (int i = 0; i < n && first + i < s.samples; ++i) {
        const int o = saturatedUnits(s.layout.counter(texel[c], i), s.opacity_levels);
        occluded[static_cast<size_t>(first) + static_cast<size_t>(i)] = o;
        units += o;
      }
    }
  }
  return units;
}

// A textured light's emission density under unit point q (nearest).
inline float sampleEmission(const DcsSettings& s, const raster::PrecisionModel& model,
                            const glm::vec2& q) {
  return raster::sample(*s.emission, raster::SamplerState{}, model, (q.x + 1.0f) * 0.5f,
                        (q.y + 1.0f) * 0.5f)
      .r;
}

// V = 1 - (occluded units) / (N levels), the count exact and one rounding
// (levels = 1: the occluded samples over N); a textured light's samples
// weighted by the emission under each (the slides' V = (1/N) sum_i (L_i -
// L_i Sat(D_i)), normalised by sum_i L_i so that an untextured light is the
// same formula): V = sum of L_i (1 - Sat(D_i)) / sum of L_i, summed in
// sample order (a wholly visible sample adds L_i itself, no product).
struct DcsVisibility {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  std::array<const raster::Texture*, kDcsMaxTargets> counters{};
  const DcsSettings* settings = nullptr;
  std::atomic<uint64_t>* counts = nullptr;  // kDcsResolveCounts
  std::array<const raster::Texture*, kDcsMaxTargets + 3> sampledTextures() const {
    std::array<const raster::Texture*, kDcsMaxTargets + 3> t{};
    for (int i = 0; i < kDcsMaxTargets; ++i)
      t[static_cast<size_t>(i)] = counters[static_cast<size_t>(i)];
    t[kDcsMaxTargets] = settings->emission;
    t[kDcsMaxTargets + 1] = settings->emission != nullptr ? settings->sample_points : nullptr;
    t[kDcsMaxTargets + 2] = settings->emission != nullptr ? settings->transforms : nullptr;
    return t;
  }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const DcsSettings& s = *settings;
    // Sat(D_i) in units; decodeOccludedUnits writes entries [0, samples), all
    // that is read (zeroing all 128 was 4% of the pass).
    std::array<int, kDcsMaxSamples> occluded;  // NOLINT(cppcoreguidelines-pro-type-member-init)
    const int occluded_units = decodeOccludedUnits(s, counters, in.x, in.y, occluded, counts);
    if (s.emission == nullptr) {
      const int all = s.samples * s.opacity_levels;
      const float v = static_cast<float>(all - occluded_units) / static_cast<float>(all);
      out.color[0] = glm::vec4(v, 0.0f, 0.0f, 1.0f);
      return;
    }
    out.color[0] = glm::vec4(weightedVisibility(s, *in.model, in.x, in.y, occluded), 0, 0, 1);
  }
  float weightedVisibility(const DcsSettings& s, const raster::PrecisionModel& model, int x, int y,
                           const std::array<int, kDcsMaxSamples>& occluded) const {
    std::array<glm::vec2, kDcsMaxSamples> points;
    loadSamplePoints(s, points);
    const glm::vec4 m = s.transforms != nullptr ? s.transforms->fetch(x % s.tile, y % s.tile)
                                                : glm::vec4(1, 0, 0, 1);
    float visible = 0.0f, total = 0.0f;
    for (int k = 0; k < s.samples; ++k) {
      const glm::vec2 q = pixelSamplePoint(m, points[static_cast<size_t>(k)]);
      const float l = sampleEmission(s, model, q);
      total += l;
      const int o = occluded[static_cast<size_t>(k)];
      if (o == 0)
        visible += l;
      else if (o < s.opacity_levels)
        visible +=
            l * (static_cast<float>(s.opacity_levels - o) / static_cast<float>(s.opacity_levels));
    }
    if (!(total > 0.0f)) {
      counts[kDcsDarkPixels].fetch_add(1, std::memory_order_relaxed);
      return 1.0f;
    }
    return visible / total;
  }
};

// The interleaved-sampling filter (Keller & Heidrich 2001; Segovia et al.
// 2006: interleaved patterns recombined after shading): each receiver's V
// becomes the mean of V over the 4 x 4 window [x - 1, x + 2] x [y - 1, y + 2]
// (the tile of 16 patterns around it) among the receivers whose point lies
// within `reach` pixel footprints of its own (footprint = distance to the
// eye x `pixel_angle`): the discontinuity test that keeps a caster's V off
// the ground behind it. Summed in window order, one division.
template <class T>
struct InterleaveWindow {
  glm::vec<3, T> eye{0};
  T pixel_angle = 0;  // 2 tan(fov_y / 2) / height
  T reach = 2;        // measured best of 2, 4 and 8 on default at 512² (precision.md §24)
  // `at(x, y, p, v)` gives pixel (x, y)'s point and V, false off the receivers.
  template <class At>
  T filtered(int x, int y, const glm::vec<3, T>& centre, T centre_v, const At& at) const {
    const glm::vec<3, T> d = centre - eye;
    const T footprint = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z) * pixel_angle * reach;
    T sum = 0;
    int count = 0;
    for (int dy = -1; dy <= 2; ++dy) {
      for (int dx = -1; dx <= 2; ++dx) {
        glm::vec<3, T> p{0};
        T v = 0;
        if (dx == 0 && dy == 0) {
          p = centre, v = centre_v;
        } else if (!at(x + dx, y + dy, p, v)) {
          continue;
        }
        const glm::vec<3, T> e = p - centre;
        if (!(e.x * e.x + e.y * e.y + e.z * e.z <= footprint * footprint)) continue;
        sum += v;
        ++count;
      }
    }
    return sum / static_cast<T>(count);
  }
};

struct DcsInterleaveFilter {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* positions = nullptr;   // w = 0 off the receivers
  const raster::Texture* visibility = nullptr;  // V before the filter (R32F)
  InterleaveWindow<float> window;
  std::array<const raster::Texture*, 2> sampledTextures() const { return {positions, visibility}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const glm::vec4 c = positions->fetch(in.x, in.y);
    const float v = visibility->fetch(in.x, in.y).r;
    const float f =
        window.filtered(in.x, in.y, glm::vec3(c), v, [&](int x, int y, glm::vec3& p, float& pv) {
          const glm::vec4 q = positions->fetch(x, y);
          if (q.w == 0.0f) return false;  // outside or no receiver
          p = glm::vec3(q);
          pv = visibility->fetch(x, y).r;
          return true;
        });
    out.color[0] = glm::vec4(f, 0.0f, 0.0f, 1.0f);
  }
};

}  // namespace shaders
