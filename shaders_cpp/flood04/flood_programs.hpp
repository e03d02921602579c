// flood04's fragment programs (Arvo, Hirvikorpi & Tyystjärvi 2004, section
// 4), one per pass: the occluders' light-space coordinates into the shadow
// map's colour target; the map's silhouette texels; the camera pixels'
// classification (outer, inner) with their own and their occluder's
// coordinates; the boundary pass (the paper's 3x3 Laplacian, the silhouette
// check, the first V); one flood-fill pass (ping-pong); and the resolve into
// the frame's V. Every buffer is read by texel fetch at the pixel's own
// coordinates, as the paper's image-space passes do, so the formats'
// rounding is part of the result. Coordinates are relative to the light's
// centre. Buffer layouts:
//   points   (coords format): P - Lc, class (0 no receiver, 1 outer, 2 inner)
//   occluder (coords format): Q - Lc of an inner pixel's texel, 1 + silhouette (0: none)
//   state    (coords format): the carried Q - Lc, 1 when processed (0: not)
//   V        (RGBA8 or R32F): V in channel 0
#pragma once

#include <array>
#include <utility>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/flood04/flood_visibility.hpp"
#include "shaders_cpp/gpu_math.hpp"
#include "shaders_cpp/shadow_map.hpp"

namespace shaders {

// How V comes from the line: the analytic cap (float, the polynomial atan2)
// or the paper's 2D coverage texture (section 3.3) indexed by X in the
// light plane's frame, filtered bilinearly with the device's sub-texel
// weights.
struct FloodCoverage {
  float radius = 0.0f;
  const raster::Texture* table = nullptr;  // null: analytic
  bool bilinear = true;

  // V of a pixel at p (inner or not) through q; false when the line misses.
  bool visibility(const raster::PrecisionModel& model, const glm::vec3& p, const glm::vec3& q,
                  bool inner, float& v) const {
    const FloodLine<float> line = floodLine(p, q, radius);
    if (!line.meets) return false;
    float cap = 0.0f;
    if (table == nullptr) {
      cap = capFraction(line.u, atan2Approx);
    } else {
      const glm::vec2 xy = planeCoordinates(p, line.x, radius);
      raster::SamplerState sampler;
      sampler.filter = bilinear ? raster::Filter::Bilinear : raster::Filter::Nearest;
      cap = raster::sample(*table, sampler, model, xy.x * 0.5f + 0.5f, xy.y * 0.5f + 0.5f).r;
    }
    v = floodVisibility(cap, inner);
    return true;
  }
};

// The map's silhouette texels (the paper's boundary verification): a
// covered texel is a silhouette texel when one of its 8 neighbours in the
// face is uncovered or lies farther from the light by more than `gap` of
// its own distance (a depth discontinuity: this texel's occluder stands in
// front of another surface). Writes 1 (silhouette) or 0 into an R8 target.
struct MapSilhouettes {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* coords = nullptr;  // one face's OccluderCoordinates
  float gap = 0.05f;
  std::array<const raster::Texture*, 1> sampledTextures() const { return {coords}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    const auto texel = [&](int i, int j) {
      const glm::vec4 c = coords->fetch(i, j);
      return std::pair{c.a != 0.0f, glm::vec3(c)};
    };
    const bool edge = silhouetteTexel(in.x, in.y, coords->width(), gap, texel);
    out.color[0] = glm::vec4(edge ? 1.0f : 0.0f);
  }
};

// Pass 2, over the receivers (depth EQUAL): the hard shadow from the
// light's centre (one comparison against the cube map, hard-sm's rule),
// the pixel's own coordinates and class, and for an inner pixel its
// occluding texel's coordinates and silhouette flag.
struct FloodClassify {
  static constexpr raster::FragmentTraits traits{.varyings = 3, .color_targets = 2};
  CubeShadowLookup depth;                              // kernel 1
  std::array<const raster::Texture*, 6> coords{};      // OccluderCoordinates per face
  std::array<const raster::Texture*, 6> silhouette{};  // MapSilhouettes per face
  std::array<const raster::Texture*, 18> all{};        // what sampledTextures() lists
  const std::array<const raster::Texture*, 18>& sampledTextures() const { return all; }
  void bind() {
    for (int f = 0; f < 6; ++f) {
      all[f] = depth.faces[f];
      all[6 + f] = coords[f];
      all[12 + f] = silhouette[f];
    }
  }

  void operator()(const raster::FragmentInput<3>& in, raster::FragmentOutput<2>& out) const {
    const glm::vec3 p(in.varyings[0], in.varyings[1], in.varyings[2]);
    const CubeMapPoint<float> m = cubeMapPoint(depth.face_matrix, depth.size, depth.light, p);
    const int f = m.face;
    const int i = std::clamp(static_cast<int>(std::floor(m.x)), 0, depth.size - 1);
    const int j = std::clamp(static_cast<int>(std::floor(m.y)), 0, depth.size - 1);
    const bool inner = !(m.depth <= depth.faces[f]->fetch(i, j).r);
    out.color[0] = glm::vec4(p - depth.light, inner ? 2.0f : 1.0f);
    if (inner) {
      const glm::vec4 q = coords[f]->fetch(i, j);
      out.color[1] = glm::vec4(glm::vec3(q), 1.0f + silhouette[f]->fetch(i, j).r);
    } else {
      out.color[1] = glm::vec4(0.0f);
    }
  }
};

// Pass 3, full screen: boundary pixels (inner, with a lit neighbour: the
// Laplacian of the lit image, -1 around +8, is negative) whose occluding
// texel is a silhouette texel (or any texel, with verification off) start
// the flood with V through their own occluder; every other pixel gets its
// class's V (outer 1, inner 0).
struct FloodBoundary {
  static constexpr raster::FragmentTraits traits{.color_targets = 2};
  const raster::Texture* points = nullptr;
  const raster::Texture* occluder = nullptr;
  FloodCoverage coverage;
  bool verify = true;
  std::array<const raster::Texture*, 3> sampledTextures() const {
    return {points, occluder, coverage.table};
  }

  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<2>& out) const {
    const glm::vec4 here = points->fetch(in.x, in.y);
    out.color[0] = glm::vec4(0.0f);
    out.color[1] = glm::vec4(here.a == 2.0f ? 0.0f : 1.0f);
    if (here.a != 2.0f) return;
    const auto lit = [&](int x, int y) { return points->fetch(x, y).a == 1.0f; };
    const glm::vec4 occ = occluder->fetch(in.x, in.y);
    if (!hasLitNeighbour(in.x, in.y, lit) || occ.a == 0.0f || (verify && occ.a != 2.0f)) return;
    float v = 0.0f;
    if (!coverage.visibility(*in.model, glm::vec3(here), glm::vec3(occ), true, v)) return;
    out.color[0] = glm::vec4(glm::vec3(occ), 1.0f);
    out.color[1] = glm::vec4(v);
  }
};

// One flood-fill pass, full screen (or over the last pass's new pixels and
// their ring): a processed pixel keeps its state; an unprocessed receiver
// pixel evaluates the line through each processed neighbour's occluder (8
// neighbours, rows top to bottom, left to right) and keeps the darkest V
// (outer pixels) or the brightest (inner pixels), the first of equals, and
// that neighbour's occluder; when no line meets the light it stays as it
// was. Reads the previous pass's state and V, writes the other pair.
struct FloodSpread {
  static constexpr raster::FragmentTraits traits{.color_targets = 2};
  const raster::Texture* points = nullptr;
  const raster::Texture* state = nullptr;
  const raster::Texture* visibility = nullptr;
  FloodCoverage coverage;
  std::array<const raster::Texture*, 4> sampledTextures() const {
    return {points, state, visibility, coverage.table};
  }

  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<2>& out) const {
    const glm::vec4 own = state->fetch(in.x, in.y);
    out.color[0] = own;
    out.color[1] = visibility->fetch(in.x, in.y);
    if (own.a != 0.0f) return;
    const glm::vec4 here = points->fetch(in.x, in.y);
    if (here.a == 0.0f) return;
    const bool inner = here.a == 2.0f;
    const glm::vec3 p(here);
    bool found = false;
    float best = 0.0f;
    glm::vec3 best_q(0.0f);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const glm::vec4 n = state->fetch(in.x + dx, in.y + dy);
        if (n.a == 0.0f) continue;
        float v = 0.0f;
        if (!coverage.visibility(*in.model, p, glm::vec3(n), inner, v)) continue;
        if (!found || (inner ? v > best : v < best)) {
          found = true;
          best = v;
          best_q = glm::vec3(n);
        }
      }
    }
    if (!found) return;
    out.color[0] = glm::vec4(best_q, 1.0f);
    out.color[1] = glm::vec4(best);
  }
};

// The resolve, over the receivers of the frame: V from the enlarged image
// (section 3.2), `margin` pixels in from its corner.
struct FloodResolve {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* visibility = nullptr;
  int margin = 0;
  std::array<const raster::Texture*, 1> sampledTextures() const { return {visibility}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    out.color[0] = glm::vec4(visibility->fetch(in.x + margin, in.y + margin).r);
  }
};

}  // namespace shaders
