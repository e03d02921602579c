// Shadow-map lookups (Williams 1978) for an omni light: six 90-degree depth
// maps around the light's centre. The fragment program takes the shading
// point's world position (varyings 0..2), picks the face of the largest
// |P - Lc| component (ties x before y before z, as GL's cube maps), projects
// P with that face's matrix (float, each product rounded: -ffp-contract=off),
// and compares its window depth with the map's texels: lit iff
// depth <= stored (the maps were rendered with slope-scaled bias). PCF
// (Reeves et al. 1987) averages the k x k comparisons around the texel
// (clamped to the face's edge). Writes V to colour target 0.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"

namespace shaders {

// Face of the cube for direction d: 0..5 = +X, -X, +Y, -Y, +Z, -Z.
inline int cubeFaceIndex(const glm::vec3& d) {
  const float ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
  if (ax >= ay && ax >= az) return d.x >= 0.0f ? 0 : 1;
  if (ay >= az) return d.y >= 0.0f ? 2 : 3;
  return d.z >= 0.0f ? 4 : 5;
}

struct CubeShadowLookup {
  static constexpr raster::FragmentTraits traits{.varyings = 3, .color_targets = 1};

  glm::vec3 light{0.0f};
  std::array<std::array<float, 16>, 6> face_matrix{};  // column-major view-projection
  std::array<const raster::Texture*, 6> faces{};       // the faces' depth maps
  int size = 0;                                        // texels per side
  int kernel = 1;                                      // k x k taps (odd)
  const std::array<const raster::Texture*, 6>& sampledTextures() const { return faces; }

  void operator()(const raster::FragmentInput<3>& in, raster::FragmentOutput<1>& out) const {
    const glm::vec3 p(in.varyings[0], in.varyings[1], in.varyings[2]);
    const int f = cubeFaceIndex(p - light);
    const std::array<float, 16>& m = face_matrix[f];
    float c[4];
    for (int r = 0; r < 4; ++r)
      c[r] = m[r] * p.x + m[4 + r] * p.y + m[8 + r] * p.z + m[12 + r];
    // NDC to texel space and window depth (GL depth range [0, 1]); y down.
    const float x = (c[0] / c[3] * 0.5f + 0.5f) * static_cast<float>(size);
    const float y = (0.5f - c[1] / c[3] * 0.5f) * static_cast<float>(size);
    const float depth = c[2] / c[3] * 0.5f + 0.5f;
    const int i0 = static_cast<int>(std::floor(x)), j0 = static_cast<int>(std::floor(y));
    const int h = kernel / 2;
    int lit = 0;
    for (int dj = -h; dj <= h; ++dj) {
      for (int di = -h; di <= h; ++di) {
        const int i = std::clamp(i0 + di, 0, size - 1), j = std::clamp(j0 + dj, 0, size - 1);
        lit += depth <= faces[f]->fetch(i, j).r;
      }
    }
    out.color[0] = glm::vec4(static_cast<float>(lit) / static_cast<float>(kernel * kernel));
  }
};

// The lookup's V times a weight: one sample's share of an accumulation.
struct WeightedCubeShadowLookup {
  static constexpr raster::FragmentTraits traits = CubeShadowLookup::traits;
  CubeShadowLookup lookup;
  float weight = 1.0f;
  const std::array<const raster::Texture*, 6>& sampledTextures() const { return lookup.faces; }
  void operator()(const raster::FragmentInput<3>& in, raster::FragmentOutput<1>& out) const {
    lookup(in, out);
    out.color[0] *= weight;
  }
};

}  // namespace shaders
