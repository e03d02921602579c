#include "pipeline/passes/cube_shadow_maps.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

#include "pipeline/scene/camera.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/lighting.hpp"

namespace pipeline {

namespace {

// Faces +X, -X, +Y, -Y, +Z, -Z: direction and up (GL's cube-map frames).
constexpr double kFaceDir[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                   {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
constexpr double kFaceUp[6][3] = {{0, -1, 0}, {0, -1, 0}, {0, 0, 1},
                                  {0, 0, -1}, {0, -1, 0}, {0, -1, 0}};

}  // namespace

std::vector<ParamSpec> cubeShadowMapParams() {
  return {
      param::integer("map_size", 16, 4096, 512, "texels per side of each cube face"),
      param::choice("format", {"D24", "D32F"}, "D24", "depth format of the maps"),
      param::integer("constant_bias", 0, 1 << 20, 16,
                     "D3D11 constant depth bias, in units of the format's resolution"),
      param::number("slope_bias", 0.0, 64.0, 2.0,
                    "D3D11 slope-scaled depth bias (times the depth slope)"),
      param::number("near", 1e-6, 1e6, 0.02, "near plane of the maps' projections (world units)")};
}

CubeShadowMaps renderCubeShadowMaps(VisibilityPass& pass, const glm::dvec3& light,
                                    const CubeShadowMapOptions& options,
                                    const raster::ColorFormat* coords, bool every_object) {
  // Far plane past every vertex of the scene.
  double far = 0.0;
  for (const SceneObject& o : pass.scene.objects)
    for (const glm::vec3& p : o.mesh.positions)
      far = std::max(far, glm::length(glm::dvec3(p) - light));
  far = far * 1.01 + 1e-3;
  CubeShadowMaps maps;
  maps.size = options.size;
  maps.near = options.near;
  maps.far = far;
  raster::PipelineState st;
  st.depth_stencil.depth_test = true;
  st.depth_stencil.depth_write = true;
  st.rasterizer.depth_bias = options.constant_bias;
  st.rasterizer.slope_scaled_depth_bias = options.slope_bias;
  const double near = options.near;
  for (int f = 0; f < 6; ++f) {
    const glm::dvec3 dir(kFaceDir[f][0], kFaceDir[f][1], kFaceDir[f][2]);
    const glm::dvec3 up(kFaceUp[f][0], kFaceUp[f][1], kFaceUp[f][2]);
    const Mat4 vp = multiply(perspective(90.0, 1.0, near, far), lookAt(light, light + dir, up));
    maps.view_projections[f] = vp;
    for (int k = 0; k < 16; ++k)
      maps.matrices[f][k] = static_cast<float>(vp[k]);
    auto ds =
        std::make_unique<raster::DepthStencilSurface>(options.size, options.size, options.format);
    ds->clear(1.0f, 0);
    raster::Framebuffer fb;
    fb.depth_stencil = ds.get();
    if (coords != nullptr) {
      maps.coords.push_back(
          std::make_unique<raster::ColorSurface>(options.size, options.size, *coords));
      maps.coords.back()->clearColor(glm::vec4(0.0f));
      fb.color[0] = maps.coords.back().get();
    }
    std::vector<std::vector<glm::vec4>> clip(pass.scene.objects.size());
    std::vector<std::vector<shaders::LitVertex>> points(pass.scene.objects.size());
    const shaders::OccluderCoordinates occluder{glm::vec3(light)};
    raster::BatchScope batch(pass.device);
    for (size_t o = 0; o < pass.scene.objects.size(); ++o) {
      if (!pass.scene.objects[o].casts && !every_object) continue;
      for (const glm::vec3& p : pass.scene.objects[o].mesh.positions) {
        clip[o].push_back(transformToClip(vp, p));
        if (coords != nullptr) points[o].push_back({clip[o].back(), p, {}, {}});
      }
      pass.device.labelDraws(pass.scene.objects[o].name);
      const std::span<const uint32_t> indices(pass.geometry.objects[o].indices);
      if (coords != nullptr) {
        pass.device.draw(fb, st, std::span<const shaders::LitVertex>(points[o]), indices,
                         shaders::LitVertexProgram{}, occluder);
      } else {
        pass.device.draw(fb, st, std::span<const glm::vec4>(clip[o]), indices,
                         shaders::ClipPositionVertex{}, raster::NullFragment{});
      }
    }
    pass.device.labelDraws("");
    pass.log.add(batch.submit());
    pass.log.noteBuffer(
        (every_object ? "scene depth face " : "shadow map face ") + std::to_string(f), *ds);
    if (coords != nullptr)
      pass.log.noteBuffer("occluder coordinates face " + std::to_string(f), *maps.coords.back());
    maps.faces.push_back(std::move(ds));
  }
  return maps;
}

shaders::CubeShadowLookup cubeShadowLookup(const CubeShadowMaps& maps, const glm::dvec3& light,
                                           int kernel, std::vector<raster::Texture>& textures) {
  textures.clear();
  for (const auto& face : maps.faces)
    textures.push_back(raster::Texture::depth2D(*face));
  shaders::CubeShadowLookup fs;
  fs.light = glm::vec3(light);
  fs.face_matrix = maps.matrices;
  fs.size = maps.size;
  fs.kernel = kernel;
  for (int f = 0; f < 6; ++f)
    fs.faces[f] = &textures[f];
  return fs;
}

CubeShadowMapOptions CubeShadowMapOptions::parse(const ParamValues& params) {
  CubeShadowMapOptions o;
  o.size = params.integer("map_size");
  o.format = params.choice("format") == "D32F" ? raster::DepthFormat::D32_FLOAT_S8_UINT
                                               : raster::DepthFormat::D24_UNORM_S8_UINT;
  o.constant_bias = params.integer("constant_bias");
  o.slope_bias = static_cast<float>(params.number("slope_bias"));
  o.near = params.number("near");
  return o;
}

}  // namespace pipeline
