#include "pipeline/passes/shadow_volumes.hpp"

#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/passes/pass_states.hpp"
#include "shaders_cpp/basic.hpp"

namespace pipeline {

std::vector<ParamSpec> shadowVolumeParams(const std::string& doc_prefix) {
  return {param::choice("mode", {"auto", "zpass", "zfail"}, "auto",
                        doc_prefix +
                            "stencil counting: z-pass, z-fail with caps, or auto (z-fail only when "
                            "the eye is inside a shadow volume)"),
          param::number("extrusion", 0.0, 1e9, 0.0,
                        doc_prefix +
                            "distance the silhouette is extruded from the light; 0 = to infinity "
                            "(w = 0)")};
}

VolumeCounting chooseVolumeCounting(const VisibilityPass& pass, const std::string& mode,
                                    const glm::dvec3& point) {
  if (mode == "zpass") return VolumeCounting::ZPass;
  if (mode == "zfail") return VolumeCounting::ZFail;
  for (const SceneObject& obj : pass.scene.objects) {
    if (obj.casts && segmentHitsMesh(obj.mesh, pass.scene.camera.eye, point))
      return VolumeCounting::ZFail;
  }
  return VolumeCounting::ZPass;
}

void prepareShadowVolumes(VisibilityPass& pass, const glm::dvec3& point, double extrusion,
                          VolumeCounting counting, ShadowVolumeStorage& storage) {
  storage.clip.assign(pass.scene.objects.size(), {});
  storage.indices.assign(pass.scene.objects.size(), {});
  for (size_t i = 0; i < pass.scene.objects.size(); ++i) {
    const SceneObject& obj = pass.scene.objects[i];
    if (!obj.casts) continue;
    const ShadowVolumeMesh volume =
        shadowVolume(obj.mesh, pass.geometry.objects[i].adjacency, point, extrusion,
                     counting == VolumeCounting::ZFail);
    for (const glm::dvec4& p : volume.positions)
      storage.clip[i].push_back(transformToClip(pass.geometry.view_projection, p));
    for (const auto& t : volume.triangles)
      storage.indices[i].insert(storage.indices[i].end(), t.begin(), t.end());
  }
}

void recordShadowVolumes(VisibilityPass& pass, const glm::dvec3& point, double extrusion,
                         VolumeCounting counting, ShadowVolumeStorage& storage) {
  const raster::PipelineState volumes =
      stencilVolumeCountingPass(counting == VolumeCounting::ZPass);
  prepareShadowVolumes(pass, point, extrusion, counting, storage);
  for (size_t i = 0; i < storage.clip.size(); ++i) {
    if (!pass.scene.objects[i].casts) continue;
    pass.device.labelDraws(pass.scene.objects[i].name);
    pass.device.draw(pass.framebuffer, volumes, std::span<const glm::vec4>(storage.clip[i]),
                     std::span<const uint32_t>(storage.indices[i]), shaders::ClipPositionVertex{},
                     raster::NullFragment{});
  }
  pass.device.labelDraws("");
}

void countShadowVolumes(VisibilityPass& pass, const glm::dvec3& point, double extrusion,
                        VolumeCounting counting) {
  ShadowVolumeStorage storage;
  raster::BatchScope batch(pass.device);
  recordShadowVolumes(pass, point, extrusion, counting, storage);
  pass.log.add(batch.submit());
}

void markStencilShadowed(VisibilityPass& pass) {
  PassScope scope(pass.log, "visibility from stencil");
  drawWhereStencil(pass, pass.visibility, raster::CompareFunc::NotEqual,
                   shaders::ConstantColor{glm::vec4(0.0f)});
  scope.end({{"V", &pass.visibility, nullptr}});
}

void hardShadowVolumes(VisibilityPass& pass, const std::string& pass_name, const glm::dvec3& point,
                       double extrusion, VolumeCounting counting, bool dump_stencil) {
  PassScope scope(pass.log, pass_name);
  countShadowVolumes(pass, point, extrusion, counting);
  if (dump_stencil) {
    scope.end({{"stencil", nullptr, pass.framebuffer.depth_stencil}});
  } else {
    scope.end();
  }
  markStencilShadowed(pass);
}

void pointLightFallback(VisibilityPass& pass, const std::string& pass_name) {
  const glm::dvec3 c = pass.scene.lights[pass.light].center;
  hardShadowVolumes(pass, pass_name, c, 0.0, chooseVolumeCounting(pass, "auto", c), false);
}

ShadowVolumeOptions ShadowVolumeOptions::parse(const ParamValues& params) {
  return {params.choice("mode"), params.number("extrusion")};
}

}  // namespace pipeline
