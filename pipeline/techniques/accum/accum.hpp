// `accum`: Heckbert & Herf 1997 — N hard shadows from N stratified points
// on the light (light_samples.hpp, the reference's sample set; a spherical
// light's disk faces the receivers' centre), each by stencil shadow volumes
// (method sv) or cube shadow maps (sm), accumulated by additive blending of
// 1/N per lit sample into either a float32 target or, as the accumulation
// buffers of the time, an RGBA8 target (buffer rgba8: 1/N is stored as
// round(255/N)/255 and the sum saturates, so that quantization is
// reproduced). A textured rect light weighs each sample by its share of the
// emission under the samples instead of 1/N (light_emission.hpp); samples on
// black texels are skipped and counted. A last pass copies the sum into V.
#pragma once

#include "pipeline/frame/technique.hpp"

namespace pipeline {

class Accumulation final : public Technique {
 public:
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;
  bool weighsEmission() const override { return true; }
  bool samplesDiskLights() const override { return true; }
};

}  // namespace pipeline
