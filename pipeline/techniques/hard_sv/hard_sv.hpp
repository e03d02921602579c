// `hard-sv`: stencil shadow volumes from the light's centre (Crow 1977,
// Heidmann 1991, Everitt & Kilgard 2002), the hard-shadow baseline. Pass 1
// draws every caster's volume (passes/shadow_volumes.hpp) with the camera's depth, depth writes
// off, depth clamp on, and two-sided stencil: z-pass (INCR_WRAP front / DECR_WRAP back where the
// depth test passes) or z-fail with both caps (INCR_WRAP back / DECR_WRAP front where it fails).
// `auto` picks z-fail exactly when the eye is inside a volume (the segment eye-light meets a
// caster), where z-pass would start counting at the wrong value. Pass 2 writes V = 0 where stencil
// != 0 with a full-screen draw. V is 0 or 1.
#pragma once

#include "pipeline/frame/technique.hpp"

namespace pipeline {

class HardShadowVolumes final : public Technique {
 public:
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;
};

}  // namespace pipeline
