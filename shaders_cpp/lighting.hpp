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
#include <type_traits>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/lanes.hpp"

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
// machine), in T (float in the programs, simd::f8 in their row form, double
// in the twins).
template <class T>
T powIntT(T x, int n) {
  T result, base = x;
  if constexpr (std::is_arithmetic_v<T>) {
    result = 1;
  } else {
    result = raster::simd::splat<T>(1);  // a lane vector (lanes.hpp)
  }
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

  // One sample or a block row's eight lanes (raster/fragment_lanes.hpp), one body.
  template <class In, class Out>
  void operator()(const In& in, Out& out) const {
    using F = lanes::LaneOf<In>;
    const lanes::Vec3<F> c = shade(in);
    lanes::writeColor(out, 0, lanes::Vec4<F>{c.x, c.y, c.z, lanes::broadcast<F>(1.0f)});
  }

 private:
  template <class In>
  auto shade(const In& in) const {
    using F = lanes::LaneOf<In>;
    using V = lanes::Vec3<F>;
    const V p{in.varyings[0], in.varyings[1], in.varyings[2]};
    V n = lanes::normalize(V{in.varyings[3], in.varyings[4], in.varyings[5]});
    if (!in.front_facing) n = -n;
    V kd = lanes::broadcast<F>(diffuse);
    if (albedo != nullptr) {
      const auto t = lanes::sampleAt(*albedo, albedo_sampler, in, in.varyings[6], in.varyings[7]);
      kd = kd * V{t.x, t.y, t.z};
    }
    const V ks = lanes::broadcast<F>(specular);
    const V e = lanes::normalize(lanes::broadcast<F>(eye) - p);
    V c = lanes::broadcast<F>(ambient) * kd;
    for (int i = 0; i < light_count; ++i) {
      const V radiance = lanes::broadcast<F>(lights[i].radiance);
      if (direct[i] != nullptr) {
        const auto d = lanes::fetchAtPixel(*direct[i], in);
        c = c + radiance * (kd * d.x + ks * d.y);
        continue;
      }
      const F v = visibility[i] != nullptr ? lanes::fetchRedAtPixel(*visibility[i], in)
                                           : lanes::broadcast<F>(1.0f);
      auto lit = v != 0.0f;
      if (!lanes::any(lit)) continue;
      const V l = lanes::normalize(lanes::broadcast<F>(lights[i].position) - p);
      const F ndotl = lanes::dot(n, l);
      lit = lanes::andNot(lit, ndotl <= 0.0f);
      if (!lanes::any(lit)) continue;
      const V h = lanes::normalize(l + e);
      const F ndoth = lanes::max(lanes::dot(n, h), lanes::broadcast<F>(0.0f));
      c = lanes::select(lit, c + (v * radiance) * (kd * ndotl + ks * powIntT(ndoth, shininess)), c);
    }
    return c;
  }
};

// Writes the receivers' world positions (LitVertex varyings 0-2), w = 1.
struct WorldPosition {
  static constexpr raster::FragmentTraits traits{.varyings = 3, .color_targets = 1};
  // One sample or a block row's eight lanes (raster/fragment_lanes.hpp), one body.
  template <class In, class Out>
  void operator()(const In& in, Out& out) const {
    using F = lanes::LaneOf<In>;
    lanes::writeColor(
        out, 0,
        lanes::Vec4<F>{in.varyings[0], in.varyings[1], in.varyings[2], lanes::broadcast<F>(1.0f)});
  }
};

}  // namespace shaders
