#include "pipeline/techniques/hard_sv/hard_sv.hpp"

#include "pipeline/passes/shadow_volumes.hpp"

namespace pipeline {

const TechniqueInfo& HardShadowVolumes::info() const {
  static const TechniqueInfo kInfo{
      "hard-sv", "stencil shadow volumes from the light centre (z-pass or z-fail), V = 0 or 1",
      "baseline (Crow 1977, Heidmann 1991, Everitt & Kilgard 2002)", shadowVolumeParams("")};
  return kInfo;
}

void HardShadowVolumes::computeVisibility(VisibilityPass& pass) const {
  const ShadowVolumeOptions options = ShadowVolumeOptions::parse(pass.params);
  const glm::dvec3 light = pass.scene.lights[pass.light].center;
  const VolumeCounting counting = chooseVolumeCounting(pass, options.mode, light);
  hardShadowVolumes(
      pass,
      counting == VolumeCounting::ZPass ? "shadow volumes (z-pass)" : "shadow volumes (z-fail)",
      light, options.extrusion, counting, true);
}

}  // namespace pipeline
