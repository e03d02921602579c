// dcs08's second output mode (the slides' "numerically solve the rendering
// equation ... merge direct lighting with the visibility queries"): instead
// of one V modulating the light centre's Blinn-Phong, every light sample
// lights the point itself, seen 1 - Sat(D_i) of the way:
//   diffuse  = sum_i w_i (1 - Sat(D_i)) max(N.L_i, 0)
//   specular = sum_i w_i (1 - Sat(D_i)) max(N.H_i, 0)^n [N.L_i > 0]
// with L_i towards sample i's world point, H_i = normalize(L_i + E), w_i =
// 1 / N (or a textured light's emission under sample i over the pixel's
// sum), in the arithmetic of T (float in DcsSampleLighting, double in the
// twin). The shading pass then adds I C (kd diffuse + ks specular) for the
// light (lighting.hpp's BlinnPhong with a direct-light texture).
#pragma once

#include <array>
#include <atomic>

#include <glm/geometric.hpp>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/dcs08/depth_complexity.hpp"
#include "shaders_cpp/lighting.hpp"

namespace shaders {

template <class T>
struct SampleShade {
  T diffuse = 0, specular = 0;
};

// Sample q (unit coordinates of the light's frame seen from P) as a world point.
template <class T>
glm::vec<3, T> dcsSampleWorldPoint(const DcsLightT<T>& l, const DcsFrameT<T>& f,
                                   const glm::vec<2, T>& q) {
  if (l.rect) return l.center + f.t * (q.x * l.half_u) + f.b * (q.y * l.half_v);
  return l.center + (f.t * q.x + f.b * q.y) * l.radius;
}

// One sample's Blinn-Phong terms at p (unit normal n, unit direction e to
// the eye), weighted, as BlinnPhong has them for the light's centre.
template <class T>
void addSampleLight(const glm::vec<3, T>& s, const glm::vec<3, T>& p, const glm::vec<3, T>& n,
                    const glm::vec<3, T>& e, int shininess, T weight, SampleShade<T>& out) {
  const glm::vec<3, T> l = glm::normalize(s - p);
  const T ndotl = glm::dot(n, l);
  if (!(ndotl > T(0))) return;
  const glm::vec<3, T> h = glm::normalize(l + e);
  const T ndoth = glm::max(glm::dot(n, h), T(0));
  out.diffuse += weight * ndotl;
  out.specular += weight * powIntT(ndoth, shininess);
}

// Per receiver (drawn per object, for its shininess): the counters decoded
// as DcsVisibility decodes them, every sample lighting the interpolated
// normal from its world point; out = (diffuse, specular, 0, 1) into RGBA32F.
struct DcsSampleLighting {
  static constexpr raster::FragmentTraits traits{.varyings = 8, .color_targets = 1};
  std::array<const raster::Texture*, kDcsMaxTargets> counters{};
  const DcsSettings* settings = nullptr;
  glm::vec3 eye{0.0f};
  int shininess = 32;
  std::array<const raster::Texture*, kDcsMaxTargets + 4> sampledTextures() const {
    std::array<const raster::Texture*, kDcsMaxTargets + 4> t{};
    for (int i = 0; i < kDcsMaxTargets; ++i)
      t[static_cast<size_t>(i)] = counters[static_cast<size_t>(i)];
    t[kDcsMaxTargets] = settings->positions;
    t[kDcsMaxTargets + 1] = settings->sample_points;
    t[kDcsMaxTargets + 2] = settings->transforms;
    t[kDcsMaxTargets + 3] = settings->emission;
    return t;
  }
  void operator()(const raster::FragmentInput<8>& in, raster::FragmentOutput<1>& out) const {
    const DcsSettings& s = *settings;
    std::array<int, kDcsMaxSamples> occluded{};
    decodeOccludedUnits(s, counters, in.x, in.y, occluded, nullptr);
    std::array<glm::vec2, kDcsMaxSamples> points;
    loadSamplePoints(s, points);
    const glm::vec4 m = s.transforms != nullptr ? s.transforms->fetch(in.x % s.tile, in.y % s.tile)
                                                : glm::vec4(1, 0, 0, 1);
    const glm::vec3 lifted(s.positions->fetch(in.x, in.y));
    const glm::vec3 p(in.varyings[0], in.varyings[1], in.varyings[2]);
    glm::vec3 n = glm::normalize(glm::vec3(in.varyings[3], in.varyings[4], in.varyings[5]));
    if (!in.front_facing) n = -n;
    const glm::vec3 e = glm::normalize(eye - p);
    const DcsFrameT<float> frame = dcsFrame(s.light, lifted);
    std::array<float, kDcsMaxSamples> weight{};
    float total = 0.0f;
    for (int k = 0; k < s.samples; ++k) {
      const glm::vec2 q = pixelSamplePoint(m, points[static_cast<size_t>(k)]);
      weight[static_cast<size_t>(k)] =
          s.emission != nullptr ? sampleEmission(s, *in.model, q) : 1.0f;
      total += weight[static_cast<size_t>(k)];
    }
    SampleShade<float> shade;
    const float levels = static_cast<float>(s.opacity_levels);
    for (int k = 0; k < s.samples && total > 0.0f; ++k) {
      const int o = occluded[static_cast<size_t>(k)];
      if (o >= s.opacity_levels || weight[static_cast<size_t>(k)] == 0.0f) continue;
      const float seen = o == 0 ? 1.0f : (levels - static_cast<float>(o)) / levels;
      const glm::vec2 q = pixelSamplePoint(m, points[static_cast<size_t>(k)]);
      addSampleLight(dcsSampleWorldPoint(s.light, frame, q), p, n, e, shininess,
                     weight[static_cast<size_t>(k)] * seen / total, shade);
    }
    out.color[0] = glm::vec4(shade.diffuse, shade.specular, 0.0f, 1.0f);
  }
};

}  // namespace shaders
