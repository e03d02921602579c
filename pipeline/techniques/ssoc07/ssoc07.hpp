// `ssoc07`: the soft shadow occlusion camera (Mo, Popescu & Wyman, GI 2007).
// The light is a sphere (a rect: the sphere of equal area). Passes, as the
// paper's section 3.2.1 suggests them: silhouette edges from the light's
// centre on the CPU with their normals from the geometry; a cube shadow map
// from the centre; each face's silhouettes extruded into quads; the quads
// rendered into two distortion maps a face (inside and outside the hard
// shadow, section 4), each texel holding the nearest silhouette point, its
// normal, z_near and z_far, the nearest region winning the depth test; and
// the eye pass: the shadow-map test, and inside a region the intensity
// 1 - d / d_max through a chain of lookups at distorted points that finds
// the overlapping penumbrae and multiplies the ones that matter. The cost of
// the maps follows the silhouettes; the eye pass's, the pixels in penumbrae.
#pragma once

#include "pipeline/frame/technique.hpp"

namespace pipeline {

class SoftShadowOcclusionCamera2007 final : public Technique {
 public:
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;
};

}  // namespace pipeline
