// Shadow volumes from a point, the passes several techniques share: the
// casters' volumes (silhouettes.hpp: robust signed side counts, extruded to
// infinity with w = 0 unless a finite distance is asked for) drawn with the
// camera's depth, depth writes off, depth clamp on, and two-sided stencil:
// z-pass (INCR_WRAP front / DECR_WRAP back where the depth test passes) or
// z-fail with both caps (INCR_WRAP back / DECR_WRAP front where it fails);
// `auto` picks z-fail exactly when the eye is inside a volume (the segment
// eye-light meets a caster). Used by hard-sv, accum, wedge02 and ssv03.
#pragma once

#include <string>
#include <vector>

#include "pipeline/frame/technique.hpp"
#include "pipeline/passes/pass_states.hpp"
#include "shaders_cpp/basic.hpp"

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

// recordShadowVolumes in a batch of its own, submitted into the open pass:
// the stencil holds the count.
void countShadowVolumes(VisibilityPass& pass, const glm::dvec3& point, double extrusion,
                        VolumeCounting counting);

// A full-screen draw of `fs` into `target` wherever the stencil compares
// `func` against 0 (NotEqual: shadowed; Equal: lit), into the open pass.
template <class FS>
void drawWhereStencil(VisibilityPass& pass, raster::ColorSurface& target, raster::CompareFunc func,
                      const FS& fs) {
  raster::Framebuffer fb = pass.framebuffer;
  fb.color[0] = &target;
  pass.log.add(pass.device.draw(fb, stencilSelectPass(func),
                                std::span<const glm::vec4>(shaders::fullScreenQuad()),
                                shaders::ClipPositionVertex{}, fs));
}

// The pass "visibility from stencil": V = 0 wherever stencil != 0.
void markStencilShadowed(VisibilityPass& pass);

// Hard shadows from a point, as one pass named `pass_name` (the volumes into
// the stencil, one batch; its stencil dumped when `dump_stencil`), then
// markStencilShadowed. hard-sv's whole technique.
void hardShadowVolumes(VisibilityPass& pass, const std::string& pass_name, const glm::dvec3& point,
                       double extrusion, VolumeCounting counting, bool dump_stencil);
// The soft techniques' answer to a light of no extent: hard shadows from its
// centre, counting chosen automatically, volumes to infinity.
void pointLightFallback(VisibilityPass& pass, const std::string& pass_name);

// The parameters every shadow-volume user shares, "mode" and "extrusion",
// their docs starting with doc_prefix, and their values parsed.
std::vector<ParamSpec> shadowVolumeParams(const std::string& doc_prefix);
struct ShadowVolumeOptions {
  std::string mode = "auto";  // auto, zpass, zfail (chooseVolumeCounting)
  double extrusion = 0.0;     // 0: to infinity
  static ShadowVolumeOptions parse(const ParamValues& params);
};

}  // namespace pipeline
