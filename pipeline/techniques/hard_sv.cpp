#include "pipeline/techniques/hard_sv.hpp"

#include "pipeline/bunny_plane.hpp"
#include "pipeline/geometry.hpp"
#include "shaders_cpp/basic.hpp"

namespace pipeline {

const TechniqueInfo& HardShadowVolumes::info() const {
  static const TechniqueInfo kInfo{
      "hard-sv",
      "stencil shadow volumes from the light centre (z-pass), V = 0 or 1",
      "baseline (Crow 1977, Heidmann 1991)",
      {{"mode",
        ParamSpec::Type::Choice,
        "zpass",
        0,
        0,
        {"zpass"},
        "stencil counting: z-pass (the camera outside every volume)"},
       {"extrusion",
        ParamSpec::Type::Float,
        0.0,
        0.0,
        1e9,
        {},
        "distance the silhouette is extruded from the light; 0 = ten times the camera's far "
        "distance"}}};
  return kInfo;
}

void recordShadowVolumes(VisibilityPass& pass, const glm::dvec3& point, double extrusion,
                         ShadowVolumeStorage& storage) {
  const raster::PipelineState volumes = zpassShadowVolumeState(false);
  storage.clip.assign(pass.scene.objects.size(), {});
  storage.indices.assign(pass.scene.objects.size(), {});
  for (size_t i = 0; i < pass.scene.objects.size(); ++i) {
    const SceneObject& obj = pass.scene.objects[i];
    if (!obj.casts) continue;
    const TriangleMesh sides =
        shadowVolumeSides(obj.mesh, pass.geometry.objects[i].adjacency, point, extrusion);
    for (const glm::vec3& p : sides.positions)
      storage.clip[i].push_back(pass.geometry.toClip(p));
    for (const auto& t : sides.triangles)
      storage.indices[i].insert(storage.indices[i].end(), t.begin(), t.end());
    pass.device.draw(pass.framebuffer, volumes, std::span<const glm::vec4>(storage.clip[i]),
                     std::span<const uint32_t>(storage.indices[i]), shaders::ClipPositionVertex{},
                     raster::NullFragment{});
  }
}

void HardShadowVolumes::computeVisibility(VisibilityPass& pass) const {
  const glm::dvec3 light = pass.scene.lights[pass.light].center;
  const double extrusion = pass.params.number("extrusion") > 0.0 ? pass.params.number("extrusion")
                                                                 : 10.0 * pass.scene.camera.far;

  pass.log.begin("shadow volumes");
  ShadowVolumeStorage storage;
  pass.device.beginBatch();
  recordShadowVolumes(pass, light, extrusion, storage);
  pass.log.add(pass.device.submitBatch());
  pass.log.end({{"stencil", nullptr, pass.framebuffer.depth_stencil}});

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
