// `hard-sv`: stencil shadow volumes from the light's centre (Crow 1977,
// Heidmann 1991, Everitt & Kilgard 2002), the hard-shadow baseline. Pass 1
// draws every caster's volume (geometry.hpp: robust signed side counts,
// extruded to infinity with w = 0 unless a finite distance is asked for)
// with the camera's depth, depth writes off, depth clamp on, and two-sided
// stencil: z-pass (INCR_WRAP front / DECR_WRAP back where the depth test
// passes) or z-fail with both caps (INCR_WRAP back / DECR_WRAP front where it
// fails). `auto` picks z-fail exactly when the eye is inside a volume (the
// segment eye-light meets a caster), where z-pass would start counting at the
// wrong value. Pass 2 writes V = 0 where stencil != 0 with a full-screen draw.
// V is 0 or 1.
#pragma once

#include "pipeline/technique.hpp"

namespace pipeline {

enum class VolumeCounting { ZPass, ZFail };

// The counting `mode` ("auto", "zpass", "zfail") resolves to for a point light
// at `point`.
VolumeCounting chooseVolumeCounting(const VisibilityPass& pass, const std::string& mode,
                                    const glm::dvec3& point);

// The casters' volumes from `point` (sides, and caps for z-fail), recorded
// into the device's open batch; extrusion 0 = to infinity. The clip-space
// vertices live in `storage` until submitBatch().
struct ShadowVolumeStorage {
  std::vector<std::vector<glm::vec4>> clip;
  std::vector<std::vector<uint32_t>> indices;
};
void recordShadowVolumes(VisibilityPass& pass, const glm::dvec3& point, double extrusion,
                         VolumeCounting counting, ShadowVolumeStorage& storage);
// The volumes' clip-space triangles only, for a technique that draws them
// with its own state (ssv03 counts them into colour targets).
void prepareShadowVolumes(VisibilityPass& pass, const glm::dvec3& point, double extrusion,
                          VolumeCounting counting, ShadowVolumeStorage& storage);

// The pass "visibility from stencil": V = 0 wherever stencil != 0.
void markStencilShadowed(VisibilityPass& pass);

// The parameters every shadow-volume user shares, "mode" and "extrusion",
// their docs starting with doc_prefix.
std::vector<ParamSpec> shadowVolumeParams(const std::string& doc_prefix);

class HardShadowVolumes final : public Technique {
 public:
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;
};

}  // namespace pipeline
