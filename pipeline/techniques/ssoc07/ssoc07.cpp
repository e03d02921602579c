#include "pipeline/techniques/ssoc07/ssoc07.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/techniques/ssoc07/distortion_edges.hpp"
#include "pipeline/techniques/ssoc07/ssoc07_exact.hpp"
#include "pipeline/techniques/ssoc07/ssoc_counts.hpp"
#include "pipeline/techniques/ssoc07/ssoc_cube.hpp"
#include "pipeline/techniques/ssoc07/ssoc_options.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/lighting.hpp"
#include "shaders_cpp/ssoc07/ssoc_programs.hpp"

namespace pipeline {

const TechniqueInfo& SoftShadowOcclusionCamera2007::info() const {
  static const TechniqueInfo kInfo{
      "ssoc07", "the soft shadow occlusion camera: a shadow map distorted near silhouettes",
      "Mo, Popescu & Wyman, A Soft Shadow Occlusion Camera, GI 2007", SsocOptions::specs()};
  return kInfo;
}

namespace {

const char* sideName(int side) {
  return side == 0 ? "outer" : "inner";
}

// The distortion maps: [side][face], side 0 the outer map (or the only one).
struct DistortionMaps {
  std::array<std::array<std::unique_ptr<raster::ColorSurface>, 6>, 2> target0, target1;
  int sides = 2;
};

// Steps 3 to 5: each face's quads into its maps, the nearest region winning.
// `scene` holds every object's depth (z_far: the surface behind a
// silhouette, caster or not).
DistortionMaps renderDistortionMaps(VisibilityPass& pass, const CubeShadowMaps& maps,
                                    const CubeShadowMaps& scene,
                                    const std::vector<WorldEdge>& edges, const glm::dvec3& light,
                                    double radius, const SsocOptions& o) {
  PassScope scope(pass.log, "distortion map");
  const double guard = 4.0 / maps.size;  // 2 texels
  std::array<FaceEdges, 6> faces;
  uint64_t face_edges = 0;
  for (int f = 0; f < 6; ++f) {
    faces[f] = faceEdges(edges, maps.view_projections[f], light, radius, o.oblique, maps.near,
                         faceFar(scene, f));
    face_edges += faces[f].edges.size();
  }
  // Distance to depth by one constant (no quad reaches farther), so which
  // region wins never hangs on which other edges a face holds.
  const float depth_scale = static_cast<float>(1.0 / (kMaxSsocReach + 2.0 * guard));
  DistortionMaps dm;
  dm.sides = o.one_map ? 1 : 2;
  raster::PipelineState st;
  st.depth_stencil.depth_test = true;
  st.depth_stencil.depth_write = true;
  st.depth_stencil.depth_func = raster::CompareFunc::Less;
  uint64_t quads = 0, skipped = 0;
  for (int f = 0; f < 6; ++f) {
    if (faces[f].edges.empty()) {  // no silhouette in the face's view: no maps, no draws
      ++skipped;
      continue;
    }
    const std::unique_ptr<raster::ColorSurface> edge_surface = edgeTexture(faces[f]);
    const raster::Texture edge_texture = raster::Texture::rectangle(*edge_surface);
    const raster::Texture depth = raster::Texture::depth2D(*scene.faces[f]);
    for (int s = 0; s < dm.sides; ++s) {
      auto make = [&] {
        auto t = std::make_unique<raster::ColorSurface>(maps.size, maps.size, o.map_format);
        t->clearColor(glm::vec4(0.0f));
        return t;
      };
      dm.target0[s][f] = make();
      dm.target1[s][f] = make();
      raster::DepthStencilSurface nearest(maps.size, maps.size,
                                          raster::DepthFormat::D32_FLOAT_S8_UINT);
      nearest.clear(1.0f, 0);
      raster::Framebuffer fb;
      fb.color[0] = dm.target0[s][f].get();
      fb.color[1] = dm.target1[s][f].get();
      fb.depth_stencil = &nearest;
      for (const bool inner : {false, true}) {
        if (!o.one_map && inner != (s == 1)) continue;
        const std::vector<glm::vec4> q = distortionQuads(faces[f], inner, guard);
        if (q.empty()) continue;
        shaders::DistortionQuads fs;
        fs.edges = &edge_texture;
        fs.depth = &depth;
        fs.size = maps.size;
        fs.inner = inner;
        fs.oblique = o.oblique;
        fs.radius = static_cast<float>(radius);
        fs.near = static_cast<float>(maps.near);
        fs.far = static_cast<float>(maps.far);
        fs.depth_scale = depth_scale;
        pass.log.add(pass.device.draw(fb, st, std::span<const glm::vec4>(q),
                                      shaders::ClipPositionVertex{}, fs));
        quads += q.size() / 6;
      }
      const std::string name = std::string("distortion map ") + (o.one_map ? "" : sideName(s)) +
                               (o.one_map ? "" : " ") + "face " + std::to_string(f);
      pass.log.noteBuffer(name + " (q, n)", *dm.target0[s][f]);
      pass.log.noteBuffer(name + " (z_near, z_far)", *dm.target1[s][f]);
    }
  }
  pass.log.count("face_edges", face_edges);
  pass.log.count("quads", quads);
  pass.log.count("faces_without_silhouettes", skipped);
  std::vector<NamedBuffer> dumped;  // --dump-passes: every map a face has
  for (int f = 0; f < 6; ++f) {
    for (int s = 0; s < dm.sides; ++s) {
      if (!dm.target0[s][f]) continue;
      const std::string side = o.one_map ? "" : std::string(sideName(s)) + "_";
      dumped.push_back({side + "q_n_face" + std::to_string(f), dm.target0[s][f].get(), nullptr});
      dumped.push_back({side + "z_face" + std::to_string(f), dm.target1[s][f].get(), nullptr});
    }
  }
  scope.end(dumped);
  return dm;
}

// The cases surface summed (a readback; a GPU would count with atomics).
void countCases(VisibilityPass& pass, const raster::ColorSurface& cases) {
  SsocCaseTotals totals;
  for (int y = 0; y < cases.height(); ++y) {
    const uint8_t* row = cases.row(y);
    for (int x = 0; x < cases.width(); ++x) {
      uint32_t v = 0;
      std::memcpy(&v, row + 4 * static_cast<size_t>(x), 4);
      totals.add(shaders::SsocCases::unpack(v));
    }
  }
  totals.record(pass.log);
}

// Sections 3.2.2 and 3.2.3 over the receivers.
void eyePass(VisibilityPass& pass, const CubeShadowMaps& maps, const DistortionMaps& dm,
             const glm::dvec3& light, double radius, const SsocOptions& o) {
  PassScope scope(pass.log, "eye pass");
  raster::ColorSurface cases(pass.visibility.width(), pass.visibility.height(),
                             raster::ColorFormat::R32_UINT);
  cases.clearInteger(0);
  std::vector<raster::Texture> textures;
  textures.reserve(6 + 24);
  shaders::SsocEyePass fs;
  fs.cube = floatCube(maps);
  fs.light = glm::vec3(light);
  fs.near = static_cast<float>(maps.near);
  fs.far = static_cast<float>(maps.far);
  fs.chain = {static_cast<float>(radius),
              static_cast<float>(o.bias),
              static_cast<float>(o.same_cos),
              static_cast<float>(o.same_texels * 2.0 / maps.size),
              o.chain,
              o.oblique};
  fs.bilinear = o.bilinear;
  fs.one_map = o.one_map;
  for (int f = 0; f < 6; ++f) {
    textures.push_back(raster::Texture::depth2D(*maps.faces[f]));
    fs.shadow[f] = &textures.back();
  }
  for (int s = 0; s < 2; ++s) {
    const int from = std::min(s, dm.sides - 1);
    for (int f = 0; f < 6; ++f) {
      if (!dm.target0[from][f]) continue;  // a face without silhouettes: null, uncovered
      textures.push_back(raster::Texture::rectangle(*dm.target0[from][f]));
      fs.map0[s][f] = &textures.back();
      textures.push_back(raster::Texture::rectangle(*dm.target1[from][f]));
      fs.map1[s][f] = &textures.back();
    }
  }
  fs.bind();
  raster::PipelineState equal;
  equal.depth_stencil.depth_test = true;
  equal.depth_stencil.depth_func = raster::CompareFunc::Equal;
  raster::Framebuffer fb = pass.framebuffer;
  fb.color[0] = &pass.visibility;
  fb.color[1] = &cases;
  for (size_t i = 0; i < pass.scene.objects.size(); ++i) {
    if (!pass.scene.objects[i].receives) continue;
    pass.device.labelDraws(pass.scene.objects[i].name);
    pass.log.add(pass.device.draw(
        fb, equal, std::span<const shaders::LitVertex>(pass.geometry.objects[i].corners),
        shaders::LitVertexProgram{}, fs));
  }
  pass.device.labelDraws("");
  pass.log.noteBuffer("cases", cases);
  countCases(pass, cases);
  scope.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace

void SoftShadowOcclusionCamera2007::computeVisibility(VisibilityPass& pass) const {
  const SsocOptions o = SsocOptions::parse(pass.params);
  const Light& light = pass.scene.lights[pass.light];
  const double radius = sphereRadius(light);
  PassScope extraction(pass.log, "silhouette extraction");
  const std::vector<WorldEdge> edges = lightSilhouettes(pass.scene, pass.geometry, light.center);
  pass.log.count("silhouette_edges", edges.size());
  extraction.end();

  PassScope map(pass.log, "shadow map");
  const CubeShadowMaps maps = renderCubeShadowMaps(pass, light.center, o.maps);
  // The depth behind a silhouette is whatever surface lies there; a scene
  // whose every object casts has it in the shadow map already.
  const bool all_cast = std::all_of(pass.scene.objects.begin(), pass.scene.objects.end(),
                                    [](const SceneObject& x) { return x.casts; });
  std::optional<CubeShadowMaps> scene_depth;
  if (!all_cast) scene_depth = renderCubeShadowMaps(pass, light.center, o.maps, nullptr, true);
  const CubeShadowMaps& scene = all_cast ? maps : *scene_depth;
  map.end({{"face0", nullptr, maps.faces[0].get()}});
  if (o.exact) {
    ssoc07ExactTwin(pass, o, maps, scene, edges, radius);
    return;
  }
  const DistortionMaps dm = renderDistortionMaps(pass, maps, scene, edges, light.center, radius, o);
  eyePass(pass, maps, dm, light.center, radius, o);
}

}  // namespace pipeline
