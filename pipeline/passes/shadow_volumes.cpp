#include "pipeline/passes/shadow_volumes.hpp"

#include "pipeline/geometry/silhouettes.hpp"
#include "shaders_cpp/basic.hpp"

namespace pipeline {

std::vector<ParamSpec> shadowVolumeParams(const std::string& doc_prefix) {
  return {{"mode",
           ParamSpec::Type::Choice,
           "auto",
           0,
           0,
           {"auto", "zpass", "zfail"},
           doc_prefix + "stencil counting: z-pass, z-fail with caps, or auto (z-fail only when "
                        "the eye is inside a shadow volume)"},
          {"extrusion",
           ParamSpec::Type::Float,
           0.0,
           0.0,
           1e9,
           {},
           doc_prefix + "distance the silhouette is extruded from the light; 0 = to infinity "
                        "(w = 0)"}};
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

namespace {

raster::PipelineState volumeState(VolumeCounting counting) {
  raster::PipelineState s;
  s.rasterizer.depth_clamp = true;  // nothing lost to the near or far plane
  s.depth_stencil.depth_test = true;
  s.depth_stencil.depth_write = false;
  s.depth_stencil.depth_func = raster::CompareFunc::Less;
  s.depth_stencil.stencil_test = true;
  if (counting == VolumeCounting::ZPass) {
    s.depth_stencil.front.pass = raster::StencilOp::IncrWrap;
    s.depth_stencil.back.pass = raster::StencilOp::DecrWrap;
  } else {
    // A light cap coincides with the receiver it lies on: LESS fails there,
    // so the cap counts as behind the point, which z-fail needs.
    s.depth_stencil.front.depth_fail = raster::StencilOp::DecrWrap;
    s.depth_stencil.back.depth_fail = raster::StencilOp::IncrWrap;
  }
  s.color_write_mask[0] = 0;
  return s;
}

}  // namespace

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
  const raster::PipelineState volumes = volumeState(counting);
  prepareShadowVolumes(pass, point, extrusion, counting, storage);
  for (size_t i = 0; i < storage.clip.size(); ++i) {
    if (!pass.scene.objects[i].casts) continue;
    pass.device.draw(pass.framebuffer, volumes, std::span<const glm::vec4>(storage.clip[i]),
                     std::span<const uint32_t>(storage.indices[i]), shaders::ClipPositionVertex{},
                     raster::NullFragment{});
  }
}

void markStencilShadowed(VisibilityPass& pass) {
  pass.log.begin("visibility from stencil");
  raster::PipelineState mark;
  mark.depth_stencil.stencil_test = true;
  mark.depth_stencil.front.func = raster::CompareFunc::NotEqual;  // ref 0
  mark.depth_stencil.back = mark.depth_stencil.front;
  raster::Framebuffer fb = pass.framebuffer;
  fb.color[0] = &pass.visibility;
  pass.log.add(pass.device.draw(fb, mark, std::span<const glm::vec4>(shaders::fullScreenQuad()),
                                shaders::ClipPositionVertex{},
                                shaders::ConstantColor{glm::vec4(0.0f)}));
  pass.log.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
