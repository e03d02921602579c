// The composition every seed paper uses: per-pixel Blinn-Phong diffuse and
// specular from each light, modulated by that light's visibility buffer V
// (a technique's result, R32F, one texel per pixel), plus an ambient term:
//   c = ka kd + sum_i V_i I_i C_i (kd max(N.L, 0) + ks max(N.H, 0)^n [N.L > 0])
// with N the interpolated normal (flipped on back faces), L towards the
// light's centre, H = normalize(L + E), E towards the eye; kd is modulated by
// the material texture when there is one. All in float; n is an integer
// (exponentiation by squaring), so no libm call is made. A light whose
// technique lit every light sample itself (dcs08's per-sample lighting)
// brings a direct-light texture instead: (diffuse, specular) factors, and
// its term is I_i C_i (kd diffuse + ks specular).
#pragma once

#include <array>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"

namespace shaders {

inline constexpr int kMaxLights = 8;

struct LitVertex {
  glm::vec4 clip;
  glm::vec3 world;
  glm::vec3 normal;
  glm::vec2 uv;
};

struct LitVertexProgram {
  raster::VertexOutput<8> operator()(const LitVertex& v) const {
    return {v.clip,
            {v.world.x, v.world.y, v.world.z, v.normal.x, v.normal.y, v.normal.z, v.uv.x, v.uv.y}};
  }
};

// x^n for an integer n >= 0, by squaring (the same products on every
// machine), in T (float in the programs, double in the twins).
template <class T>
T powIntT(T x, int n) {
  T result = 1, base = x;
  while (n > 0) {
    if (n & 1) result *= base;
    base *= base;
    n >>= 1;
  }
  return result;
}
inline float powInt(float x, int n) {
  return powIntT(x, n);
}

struct BlinnPhong {
  static constexpr raster::FragmentTraits traits{.varyings = 8, .color_targets = 1};

  struct Light {
    glm::vec3 position;
    glm::vec3 radiance;  // colour * intensity
  };
  glm::vec3 eye{0.0f};
  glm::vec3 ambient{0.0f};
  glm::vec3 diffuse{0.8f}, specular{0.0f};
  int shininess = 32;
  int light_count = 0;
  std::array<Light, kMaxLights> lights{};
  // V per light (R32F, the framebuffer's size); null = fully visible.
  std::array<const raster::Texture*, kMaxLights> visibility{};
  // Per light, the per-sample direct-light factors (RGBA32F: diffuse,
  // specular), which replace V and the centre's terms; null = V's way.
  std::array<const raster::Texture*, kMaxLights> direct{};
  const raster::Texture* albedo = nullptr;  // material texture, sampled at uv
  raster::SamplerState albedo_sampler{raster::Filter::Bilinear, raster::Wrap::Repeat,
                                      raster::Wrap::Repeat};
  std::array<const raster::Texture*, 2 * kMaxLights + 1> sampledTextures() const {
    std::array<const raster::Texture*, 2 * kMaxLights + 1> all{};
    std::copy(visibility.begin(), visibility.end(), all.begin());
    std::copy(direct.begin(), direct.end(), all.begin() + kMaxLights);
    all[2 * kMaxLights] = albedo;
    return all;
  }

  void operator()(const raster::FragmentInput<8>& in, raster::FragmentOutput<1>& out) const {
    const glm::vec3 p(in.varyings[0], in.varyings[1], in.varyings[2]);
    glm::vec3 n = glm::normalize(glm::vec3(in.varyings[3], in.varyings[4], in.varyings[5]));
    if (!in.front_facing) n = -n;
    glm::vec3 kd = diffuse;
    if (albedo != nullptr) {
      kd *= glm::vec3(
          raster::sample(*albedo, albedo_sampler, *in.model, in.varyings[6], in.varyings[7]));
    }
    const glm::vec3 e = glm::normalize(eye - p);
    glm::vec3 c = ambient * kd;
    for (int i = 0; i < light_count; ++i) {
      if (direct[i] != nullptr) {
        const glm::vec4 d = direct[i]->fetch(in.x, in.y);
        c += lights[i].radiance * (kd * d.x + specular * d.y);
        continue;
      }
      const float v = visibility[i] != nullptr ? visibility[i]->fetch(in.x, in.y).r : 1.0f;
      if (v == 0.0f) continue;
      const glm::vec3 l = glm::normalize(lights[i].position - p);
      const float ndotl = glm::dot(n, l);
      if (ndotl <= 0.0f) continue;
      const glm::vec3 h = glm::normalize(l + e);
      const float ndoth = glm::max(glm::dot(n, h), 0.0f);
      c += (v * lights[i].radiance) * (kd * ndotl + specular * powInt(ndoth, shininess));
    }
    out.color[0] = glm::vec4(c, 1.0f);
  }
};

// Writes the receivers' world positions (LitVertex varyings 0-2), w = 1.
struct WorldPosition {
  static constexpr raster::FragmentTraits traits{.varyings = 3, .color_targets = 1};
  void operator()(const raster::FragmentInput<3>& in, raster::FragmentOutput<1>& out) const {
    out.color[0] = glm::vec4(in.varyings[0], in.varyings[1], in.varyings[2], 1.0f);
  }
};

}  // namespace shaders
