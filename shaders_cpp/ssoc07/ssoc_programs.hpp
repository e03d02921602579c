// ssoc07's fragment programs (Mo, Popescu & Wyman 2007): the distortion
// map's quads (section 3.2.1, steps 4 and 5: each texel of a silhouette's
// quad computes the nearest point on that silhouette and writes it, the
// normal, z_near and z_far, with its distance as the depth, so the nearest
// region wins the depth test), and the eye pass (sections 3.2.2 and 3.2.3:
// the shadow-map test, then inside a distortion region the chain of lookups
// through distorted points, four times per fragment at the four nearest
// texels and filtered bilinearly as the paper's prototype did, or once).
// Buffer layouts:
//   edges (RGBA32F, 2 texels per edge, 1024 edges a row): (a.x, a.y, b.x, b.y),
//         (1/z_a, 1/z_b, n.x, n.y) in the face's NDC (SsocEdge)
//   distortion map, target 0 (map format): q.x, q.y, n.x, n.y
//                   target 1 (map format): z_near, z_far, 1 (covered), 0
//   eye pass: target 0 V (R32F), target 1 the cases (R32_UINT, SsocCases)
#pragma once

#include <array>
#include <cmath>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/shadow_map.hpp"
#include "shaders_cpp/ssoc07/ssoc_distortion.hpp"

namespace shaders {

inline constexpr int kSsocEdgesPerRow = 1024;

using SsocCubeF = SsocCube<float, std::array<std::array<float, 16>, 6>>;

// One face's quads into one distortion map (inner or outer): the quad of
// input triangles 2k and 2k + 1 is edge k's.
struct DistortionQuads {
  static constexpr raster::FragmentTraits traits{
      .varyings = 0, .color_targets = 2, .writes_depth = true, .may_discard = true};
  const raster::Texture* edges = nullptr;
  const raster::Texture* depth = nullptr;  // the face's shadow map
  int size = 0;
  bool inner = false, oblique = false;
  float radius = 0.0f, near = 0.0f, far = 0.0f;
  float depth_scale = 1.0f;  // distance (NDC) to depth: 1 / the widest quad
  std::array<const raster::Texture*, 2> sampledTextures() const { return {edges, depth}; }

  SsocEdge<float> edge(uint32_t k) const {
    const int i = static_cast<int>(k % kSsocEdgesPerRow) * 2,
              j = static_cast<int>(k / kSsocEdgesPerRow);
    const glm::vec4 e0 = edges->fetch(i, j), e1 = edges->fetch(i + 1, j);
    return {{e0.x, e0.y}, {e0.z, e0.w}, e1.x, e1.y, {e1.z, e1.w}};
  }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<2>& out) const {
    const float k = 2.0f / static_cast<float>(size);
    const glm::vec2 u((static_cast<float>(in.x) + 0.5f) * k - 1.0f,
                      1.0f - (static_cast<float>(in.y) + 0.5f) * k);
    const auto outside = [&](const glm::vec2& v) {
      const float n = static_cast<float>(size);
      const int i = std::clamp(static_cast<int>(std::floor((v.x * 0.5f + 0.5f) * n)), 0, size - 1);
      const int j = std::clamp(static_cast<int>(std::floor((0.5f - v.y * 0.5f) * n)), 0, size - 1);
      return linearDepth(depth->fetch(i, j).r, near, far);
    };
    float distance = 0.0f;
    const DistortionTexel<float> t = distortionTexel(edge(in.primitive / 2), u, inner, radius,
                                                     oblique, 2.0f * k, outside, distance);
    if (!t.covered) {
      out.discard = true;
      return;
    }
    out.color[0] = glm::vec4(t.q.x, t.q.y, t.n.x, t.n.y);
    out.color[1] = glm::vec4(t.z_near, t.z_far, 1.0f, 0.0f);
    out.depth = std::min(distance * depth_scale, 1.0f);
  }
};

// The eye pass over the receivers: V (target 0) and the cases (target 1).
struct SsocEyePass {
  static constexpr raster::FragmentTraits traits{.varyings = 3, .color_targets = 2};
  SsocCubeF cube;
  glm::vec3 light{0.0f};
  float near = 0.0f, far = 0.0f;
  SsocChain<float> chain;
  bool bilinear = true;
  bool one_map = false;  // inner and outer regions in one map (the outer's textures)
  std::array<const raster::Texture*, 6> shadow{};
  // [inner][face]; null for a face without silhouettes.
  std::array<std::array<const raster::Texture*, 6>, 2> map0{}, map1{};
  std::array<const raster::Texture*, 30> all{};
  const std::array<const raster::Texture*, 30>& sampledTextures() const { return all; }
  void bind() {
    for (int f = 0; f < 6; ++f) {
      all[f] = shadow[f];
      for (int s = 0; s < 2; ++s) {
        all[6 + 12 * s + f] = map0[s][f];
        all[12 + 12 * s + f] = map1[s][f];
      }
    }
  }

  // The Maps of ssocTap.
  DistortionTexel<float> texel(bool inner, int face, int i, int j) const {
    const int s = one_map ? 0 : inner ? 1 : 0;
    if (map1[s][face] == nullptr) return {};  // no silhouette in this face
    const glm::vec4 t1 = map1[s][face]->fetch(i, j);
    if (t1.z == 0.0f) return {};
    const glm::vec4 t0 = map0[s][face]->fetch(i, j);
    return {true, {t0.x, t0.y}, {t0.z, t0.w}, t1.x, t1.y};
  }
  float viewDepth(int face, int i, int j) const {
    return linearDepth(windowDepth(face, i, j), near, far);
  }
  SsocLocation<float> locate(int face, const glm::vec2& u, const glm::vec3& p) const {
    return cube.locate(face, u, p);
  }

  float windowDepth(int face, int i, int j) const { return shadow[face]->fetch(i, j).r; }

  void operator()(const raster::FragmentInput<3>& in, raster::FragmentOutput<2>& out) const {
    const glm::vec3 p(in.varyings[0], in.varyings[1], in.varyings[2]);
    SsocCases cases;
    const float v = ssocVisibility(*this, chain, bilinear, light, p, cases);
    out.color[0] = glm::vec4(v, 0.0f, 0.0f, 1.0f);
    out.icolor[1] = glm::ivec4(static_cast<int>(cases.pack()), 0, 0, 0);
  }
};

}  // namespace shaders
