#include "pipeline/techniques/accum/accum.hpp"

#include <glm/geometric.hpp>

#include "pipeline/geometry/light_emission.hpp"
#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/passes/pass_states.hpp"
#include "pipeline/passes/receivers.hpp"
#include "pipeline/passes/shadow_volumes.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/copy.hpp"
#include "shaders_cpp/shadow_map.hpp"

namespace pipeline {

const TechniqueInfo& Accumulation::info() const {
  static const TechniqueInfo kInfo = [] {
    TechniqueInfo info{
        "accum",
        "N hard shadows from samples on the light, accumulated (float32 or RGBA8)",
        "baseline (Heckbert & Herf 1997)",
        {param::integer("samples", 1, 1024, 16,
                        "N, the points on the light (a perfect square: stratified grid)"),
         param::integer("seed", 0, 1 << 30, 1, "seed of the sample jitter"),
         param::choice("method", {"sv", "sm"}, "sv",
                       "each hard shadow by shadow volumes (z-pass) or cube shadow maps"),
         param::choice("buffer", {"float32", "rgba8"}, "float32", "the accumulation target"),
         param::integer("map_size", 16, 4096, 256, "method sm: texels per cube face"),
         param::choice("format", {"D24", "D32F"}, "D24", "method sm: depth format"),
         param::integer("constant_bias", 0, 1 << 20, 16, "method sm: constant bias"),
         param::number("slope_bias", 0.0, 64.0, 2.0, "method sm: slope-scaled bias"),
         param::number("near", 1e-6, 1e6, 0.02, "method sm: near plane")}};
    for (ParamSpec& p : shadowVolumeParams("method sv: "))
      info.params.push_back(std::move(p));
    return info;
  }();
  return kInfo;
}

namespace {

struct AccumOptions {
  int samples = 16;
  uint64_t seed = 1;
  bool rgba8 = false;        // the accumulation target: RGBA8 (else R32F)
  bool shadow_maps = false;  // each hard shadow by cube shadow maps (else volumes)
  ShadowVolumeOptions volumes;
  CubeShadowMapOptions maps;
  static AccumOptions parse(const ParamValues& p) {
    return {p.integer("samples"),          static_cast<uint64_t>(p.integer("seed")),
            p.choice("buffer") == "rgba8", p.choice("method") == "sm",
            ShadowVolumeOptions::parse(p), CubeShadowMapOptions::parse(p)};
  }
};

// One sample's hard shadow by shadow volumes: lit where the count is 0,
// `weight` added there.
void addVolumeSample(VisibilityPass& pass, const glm::dvec3& point, float weight,
                     const ShadowVolumeOptions& volumes, const raster::Framebuffer& accum_fb) {
  pass.framebuffer.depth_stencil->clearStencil(0);
  ShadowVolumeStorage storage;
  raster::BatchScope batch(pass.device);
  recordShadowVolumes(pass, point, volumes.extrusion,
                      chooseVolumeCounting(pass, volumes.mode, point), storage);
  raster::PipelineState lit = stencilSelectPass(raster::CompareFunc::Equal);
  lit.blend[0] = raster::BlendState::additive();
  pass.device.draw(accum_fb, lit, std::span<const glm::vec4>(shaders::fullScreenQuad()),
                   shaders::ClipPositionVertex{}, shaders::ConstantColor{glm::vec4(weight)});
  pass.log.add(batch.submit());
}

// One sample's hard shadow by cube shadow maps: the lookup's V (0 or 1)
// times `weight`, added by the blend unit once a pixel. Where two receiver
// triangles tie in depth (a sliver's faces, within one D24 step), depth
// EQUAL passes both and the sum would count the pixel twice (V = 2: the
// stress suite's slivers_and_zero_area); the stencil lets only the first
// fragment through, the one the prepass kept (its LESS kept the first of
// equal depths, drawn in the same order): NOTEQUAL `mark`, REPLACE, a new
// mark each sample (1 to 255, the stencil cleared when they run out).
void addShadowMapSample(VisibilityPass& pass, const glm::dvec3& point, float weight,
                        const CubeShadowMapOptions& maps_options, raster::ColorSurface& accum,
                        uint8_t mark) {
  const CubeShadowMaps maps = renderCubeShadowMaps(pass, point, maps_options);
  std::vector<raster::Texture> textures;
  const shaders::CubeShadowLookup fs = cubeShadowLookup(maps, point, 1, textures);
  if (mark == 1) pass.framebuffer.depth_stencil->clearStencil(0);
  raster::PipelineState once = additiveColorPass();
  once.depth_stencil.stencil_test = true;
  once.depth_stencil.front.func = raster::CompareFunc::NotEqual;
  once.depth_stencil.front.ref = mark;
  once.depth_stencil.front.pass = raster::StencilOp::Replace;
  once.depth_stencil.back = once.depth_stencil.front;
  drawReceivers(pass, accum, once, shaders::WeightedCubeShadowLookup{fs, weight});
}

}  // namespace

void Accumulation::computeVisibility(VisibilityPass& pass) const {
  const AccumOptions options = AccumOptions::parse(pass.params);
  const Light& light = pass.scene.lights[pass.light];
  const int n = options.samples;
  const std::vector<glm::dvec2> unit = stratifiedSamples(n, options.seed);
  // The same points for every pixel (the reference's fixed_samples set).
  const std::vector<glm::dvec3> points = fixedLightSamples(pass.scene, light, unit);
  raster::ColorSurface accum(
      pass.visibility.width(), pass.visibility.height(),
      options.rgba8 ? raster::ColorFormat::RGBA8_UNORM : raster::ColorFormat::R32F);
  accum.clearColor(glm::vec4(0.0f));
  pass.log.noteBuffer("accumulation", accum);
  raster::Framebuffer accum_fb = pass.framebuffer;
  accum_fb.color[0] = &accum;
  // 1/N each, or for a textured light each sample's share of the emission
  // under the samples (a sample on a black texel is skipped and counted).
  std::vector<float> weights(points.size(), 1.0f / static_cast<float>(n));
  const std::vector<double> emitted = emissionSampleWeights(light, unit);
  for (size_t i = 0; i < emitted.size(); ++i)
    weights[i] = static_cast<float>(emitted[i]);
  uint64_t skipped = 0;
  size_t drawn = 0;  // shadow-map samples drawn: their stencil marks

  PassScope accumulate(pass.log, "accumulate " + std::to_string(n) + " hard shadows");
  for (size_t sample = 0; sample < points.size(); ++sample) {
    if (weights[sample] == 0.0f) {
      ++skipped;
    } else if (options.shadow_maps) {
      addShadowMapSample(pass, points[sample], weights[sample], options.maps, accum,
                         static_cast<uint8_t>(drawn++ % 255 + 1));
    } else {
      addVolumeSample(pass, points[sample], weights[sample], options.volumes, accum_fb);
    }
  }
  pass.log.count("dark_samples_skipped", skipped);
  pass.framebuffer.depth_stencil->clearStencil(0);  // as the frame gave it
  accumulate.end({{"accumulation", &accum, nullptr}});

  PassScope resolve(pass.log, "resolve");
  const raster::Texture source = raster::Texture::tex2D(accum);
  shaders::CopyTexel copy;
  copy.source = &source;
  drawReceivers(pass, pass.visibility, raster::PipelineState{}, copy);  // receivers only
  resolve.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
