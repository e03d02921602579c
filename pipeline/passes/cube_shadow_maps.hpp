// Cube shadow maps around a point, the passes several techniques share: six
// 90-degree faces (every direction covered, no fitting to fail) rendered from
// the casters with slope-scaled depth bias into D24 or D32F, and the lookup
// program that compares against them (shaders_cpp/shadow_map.hpp). Used by
// hard-sm, pcf, accum, flood04 and ssoc07.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "pipeline/frame/technique.hpp"
#include "shaders_cpp/shadow_map.hpp"

namespace pipeline {

// The parameters every cube-shadow-map user shares: map_size, format,
// constant_bias, slope_bias, near; and their values parsed.
std::vector<ParamSpec> cubeShadowMapParams();
struct CubeShadowMapOptions {
  int size = 512;  // texels per face side
  raster::DepthFormat format = raster::DepthFormat::D24_UNORM_S8_UINT;
  int32_t constant_bias = 16;
  float slope_bias = 2.0f;
  double near = 0.02;  // the faces' near plane (world units)
  static CubeShadowMapOptions parse(const ParamValues& params);
};

// The six faces' depth maps from point `light` into `maps` (created here),
// and the faces' view-projection matrices. With `coords`, each face also gets
// a colour target of that format holding every covered texel's occluder
// point relative to the light (xyz) and a = 1 (flood04's light-space
// coordinates); the depth bits are those of the depth-only maps.
struct CubeShadowMaps {
  std::vector<std::unique_ptr<raster::DepthStencilSurface>> faces;
  std::vector<std::unique_ptr<raster::ColorSurface>> coords;  // empty without `coords`
  std::array<std::array<float, 16>, 6> matrices{};            // as the programs use them
  std::array<Mat4, 6> view_projections{};                     // the same in double (the twins)
  int size = 0;
  double near = 0.0, far = 0.0;  // the faces' planes (world units, from the light)
};
// With `every_object`, receivers that cast nothing are drawn too (ssoc07's
// depth behind a silhouette: whatever surface lies there).
CubeShadowMaps renderCubeShadowMaps(VisibilityPass& pass, const glm::dvec3& light,
                                    const CubeShadowMapOptions& options,
                                    const raster::ColorFormat* coords = nullptr,
                                    bool every_object = false);

// The lookup program for `maps` around `light`; `textures` receives the
// faces' depth textures (they must outlive the draws).
shaders::CubeShadowLookup cubeShadowLookup(const CubeShadowMaps& maps, const glm::dvec3& light,
                                           int kernel, std::vector<raster::Texture>& textures);

}  // namespace pipeline
