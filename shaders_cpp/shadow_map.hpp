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
template <class T>
int cubeFaceIndex(const glm::vec<3, T>& d) {
  const T ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
  if (ax >= ay && ax >= az) return d.x >= T(0) ? 0 : 1;
  if (ay >= az) return d.y >= T(0) ? 2 : 3;
  return d.z >= T(0) ? 4 : 5;
}

// Where point p falls in the cube map around `light`: its face, its texel
// coordinates (x right, y down, in texels of a size x size face), its window
// depth (GL depth range [0, 1]), its normalized device coordinates and its
// clip w (the view depth along the face's axis), through the face's
// column-major view-projection `m` (each product rounded: -ffp-contract=off).
// In T: float in the programs, double in the twins. cubeFacePoint projects
// into a given face (ssoc07's lookups past a face's edge).
template <class T>
struct CubeMapPoint {
  int face = 0;
  T x = 0, y = 0, depth = 0;
  T ndc_x = 0, ndc_y = 0, w = 0;
};
template <class T, class Matrices>
CubeMapPoint<T> cubeFacePoint(const Matrices& face_matrix, int size, int face,
                              const glm::vec<3, T>& p) {
  CubeMapPoint<T> q;
  q.face = face;
  const auto& m = face_matrix[face];
  T c[4];
  for (int r = 0; r < 4; ++r)
    c[r] = T(m[r]) * p.x + T(m[4 + r]) * p.y + T(m[8 + r]) * p.z + T(m[12 + r]);
  q.ndc_x = c[0] / c[3];
  q.ndc_y = c[1] / c[3];
  q.w = c[3];
  q.x = (q.ndc_x * T(0.5) + T(0.5)) * static_cast<T>(size);
  q.y = (T(0.5) - q.ndc_y * T(0.5)) * static_cast<T>(size);
  q.depth = c[2] / c[3] * T(0.5) + T(0.5);
  return q;
}
template <class T, class Matrices>
CubeMapPoint<T> cubeMapPoint(const Matrices& face_matrix, int size, const glm::vec<3, T>& light,
                             const glm::vec<3, T>& p) {
  return cubeFacePoint(face_matrix, size, cubeFaceIndex(p - light), p);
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
    const CubeMapPoint<float> q = cubeMapPoint(face_matrix, size, light, p);
    const int f = q.face;
    const float depth = q.depth;
    const int i0 = static_cast<int>(std::floor(q.x)), j0 = static_cast<int>(std::floor(q.y));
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

// An occluder's light-space coordinates into a cube face's colour target:
// the world point (varyings 0..2) minus the light's centre, a = 1 where a
// caster covers the texel (flood04's occluder maps).
struct OccluderCoordinates {
  static constexpr raster::FragmentTraits traits{.varyings = 3, .color_targets = 1};
  glm::vec3 light{0.0f};
  void operator()(const raster::FragmentInput<3>& in, raster::FragmentOutput<1>& out) const {
    const glm::vec3 p(in.varyings[0], in.varyings[1], in.varyings[2]);
    out.color[0] = glm::vec4(p - light, 1.0f);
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
