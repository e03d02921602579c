// `hard-sv`: stencil shadow volumes from the light's centre (Crow 1977,
// Heidmann 1991), the hard-shadow baseline. Pass 1 draws every caster's
// silhouette quads (geometry.hpp, robust signed counts) with the camera's
// depth, depth writes off, two-sided stencil INCR_WRAP front / DECR_WRAP
// back (z-pass; SCENE.md pass B). Pass 2 writes V = 0 where stencil != 0
// with a full-screen draw. V is 0 or 1.
#pragma once

#include "pipeline/technique.hpp"

namespace pipeline {

// The casters' z-pass volume sides from `point`, recorded into the device's
// open batch; the clip-space vertices live in `storage` until submitBatch().
struct ShadowVolumeStorage {
  std::vector<std::vector<glm::vec4>> clip;
  std::vector<std::vector<uint32_t>> indices;
};
void recordShadowVolumes(VisibilityPass& pass, const glm::dvec3& point, double extrusion,
                         ShadowVolumeStorage& storage);

class HardShadowVolumes final : public Technique {
 public:
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;
};

}  // namespace pipeline
