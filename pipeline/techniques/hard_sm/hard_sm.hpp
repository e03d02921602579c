// `hard-sm` and `pcf`: shadow maps from the light's centre, as six
// 90-degree faces of a cube around it (every direction covered, no fitting
// to fail), rendered from the casters with slope-scaled depth bias into D24
// or D32F, then looked up per receiver pixel (shaders_cpp/shadow_map.hpp):
// one comparison (hard-sm, V 0 or 1) or a k x k percentage-closer filter.
#pragma once

#include "pipeline/frame/technique.hpp"

namespace pipeline {

class ShadowMaps final : public Technique {
 public:
  explicit ShadowMaps(bool pcf) : pcf_(pcf) {}
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;

 private:
  bool pcf_;
};

}  // namespace pipeline
