// `hard-sm` and `pcf`: shadow maps from the light's centre, as six
// 90-degree faces of a cube around it (every direction covered, no fitting
// to fail), rendered from the casters with slope-scaled depth bias into D24
// or D32F, then looked up per receiver pixel (shaders_cpp/shadow_map.hpp):
// one comparison (hard-sm, V 0 or 1) or a k x k percentage-closer filter.
#pragma once

#include "pipeline/technique.hpp"
#include "shaders_cpp/shadow_map.hpp"

namespace pipeline {

class ShadowMaps final : public Technique {
 public:
  explicit ShadowMaps(bool pcf) : pcf_(pcf) {}
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;

 private:
  bool pcf_;
};

// The six faces' depth maps from point `light` into `maps` (created here),
// and the faces' view-projection matrices. Shared with accum.
struct CubeShadowMaps {
  std::vector<std::unique_ptr<raster::DepthStencilSurface>> faces;
  std::array<std::array<float, 16>, 6> matrices{};
  int size = 0;
};
CubeShadowMaps renderCubeShadowMaps(VisibilityPass& pass, const glm::dvec3& light, int size,
                                    raster::DepthFormat format, int32_t constant_bias,
                                    float slope_bias);

// The lookup program for `maps` around `light`; `textures` receives the
// faces' depth textures (they must outlive the draws).
shaders::CubeShadowLookup cubeShadowLookup(const CubeShadowMaps& maps, const glm::dvec3& light,
                                           int kernel, std::vector<raster::Texture>& textures);
// The `format` parameter (D24 or D32F) as a depth format.
raster::DepthFormat depthFormatParam(const ParamValues& params);

// Draws every receiving object with depth EQUAL against the camera's depth
// (added to `state`) and `fs` writing into `target`.
template <class FS>
void drawReceivers(VisibilityPass& pass, raster::ColorSurface& target, raster::PipelineState state,
                   const FS& fs);

}  // namespace pipeline

#include "pipeline/techniques/shadow_maps_impl.hpp"
