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
  const glm::dvec3 light = pass.scene.lights[pass.light].center;
  const VolumeCounting counting = chooseVolumeCounting(pass, pass.params.choice("mode"), light);

  pass.log.begin(counting == VolumeCounting::ZPass ? "shadow volumes (z-pass)"
                                                   : "shadow volumes (z-fail)");
  ShadowVolumeStorage storage;
  pass.device.beginBatch();
  recordShadowVolumes(pass, light, pass.params.number("extrusion"), counting, storage);
  pass.log.add(pass.device.submitBatch());
  pass.log.end({{"stencil", nullptr, pass.framebuffer.depth_stencil}});

  markStencilShadowed(pass);
}

}  // namespace pipeline
