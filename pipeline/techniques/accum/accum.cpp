#include "pipeline/techniques/accum/accum.hpp"

#include <glm/geometric.hpp>

#include "pipeline/geometry/light_emission.hpp"
#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"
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
        {{"samples",
          ParamSpec::Type::Int,
          16,
          1,
          1024,
          {},
          "N, the points on the light (a perfect square: stratified grid)"},
         {"seed", ParamSpec::Type::Int, 1, 0, 1 << 30, {}, "seed of the sample jitter"},
         {"method",
          ParamSpec::Type::Choice,
          "sv",
          0,
          0,
          {"sv", "sm"},
          "each hard shadow by shadow volumes (z-pass) or cube shadow maps"},
         {"buffer",
          ParamSpec::Type::Choice,
          "float32",
          0,
          0,
          {"float32", "rgba8"},
          "the accumulation target"},
         {"map_size", ParamSpec::Type::Int, 256, 16, 4096, {}, "method sm: texels per cube face"},
         {"format",
          ParamSpec::Type::Choice,
          "D24",
          0,
          0,
          {"D24", "D32F"},
          "method sm: depth format"},
         {"constant_bias", ParamSpec::Type::Int, 16, 0, 1 << 20, {}, "method sm: constant bias"},
         {"slope_bias", ParamSpec::Type::Float, 2.0, 0.0, 64.0, {}, "method sm: slope-scaled bias"},
         {"near", ParamSpec::Type::Float, 0.02, 1e-6, 1e6, {}, "method sm: near plane"}}};
    for (ParamSpec& p : shadowVolumeParams("method sv: "))
      info.params.push_back(std::move(p));
    return info;
  }();
  return kInfo;
}

void Accumulation::computeVisibility(VisibilityPass& pass) const {
  const Light& light = pass.scene.lights[pass.light];
  const int n = pass.params.integer("samples");
  const std::vector<glm::dvec2> unit =
      stratifiedSamples(n, static_cast<uint64_t>(pass.params.integer("seed")));
  // The same points for every pixel (the reference's fixed_samples set).
  const std::vector<glm::dvec3> points = fixedLightSamples(pass.scene, light, unit);
  const bool rgba8 = pass.params.choice("buffer") == "rgba8";
  const bool sm = pass.params.choice("method") == "sm";
  raster::ColorSurface accum(pass.visibility.width(), pass.visibility.height(),
                             rgba8 ? raster::ColorFormat::RGBA8_UNORM : raster::ColorFormat::R32F);
  accum.clearColor(glm::vec4(0.0f));
  pass.log.noteBuffer("accumulation", accum);
  raster::Framebuffer accum_fb = pass.framebuffer;
  accum_fb.color[0] = &accum;
  raster::PipelineState add;
  add.blend[0] = raster::BlendState::additive();
  // 1/N each, or for a textured light each sample's share of the emission
  // under the samples (a sample on a black texel is skipped and counted).
  std::vector<float> weights(points.size(), 1.0f / static_cast<float>(n));
  const std::vector<double> emitted = emissionSampleWeights(light, unit);
  for (size_t i = 0; i < emitted.size(); ++i)
    weights[i] = static_cast<float>(emitted[i]);
  uint64_t skipped = 0;

  pass.log.begin("accumulate " + std::to_string(n) + " hard shadows");
  for (size_t sample = 0; sample < points.size(); ++sample) {
    const glm::dvec3& point = points[sample];
    const float weight = weights[sample];
    if (weight == 0.0f) {
      ++skipped;
      continue;
    }
    if (!sm) {
      pass.framebuffer.depth_stencil->clearStencil(0);
      ShadowVolumeStorage storage;
      pass.device.beginBatch();
      recordShadowVolumes(pass, point, pass.params.number("extrusion"),
                          chooseVolumeCounting(pass, pass.params.choice("mode"), point), storage);
      // Lit where the count is 0: add 1/N.
      raster::PipelineState lit = add;
      lit.depth_stencil.stencil_test = true;
      lit.depth_stencil.front.func = raster::CompareFunc::Equal;
      lit.depth_stencil.back = lit.depth_stencil.front;
      pass.device.draw(accum_fb, lit, std::span<const glm::vec4>(shaders::fullScreenQuad()),
                       shaders::ClipPositionVertex{}, shaders::ConstantColor{glm::vec4(weight)});
      pass.log.add(pass.device.submitBatch());
    } else {
      const CubeShadowMaps maps =
          renderCubeShadowMaps(pass, point, pass.params.integer("map_size"),
                               depthFormatParam(pass.params), pass.params.integer("constant_bias"),
                               static_cast<float>(pass.params.number("slope_bias")));
      std::vector<raster::Texture> textures;
      const shaders::CubeShadowLookup fs = cubeShadowLookup(maps, point, 1, textures);
      // The lookup's V (0 or 1) times 1/N, added by the blend unit.
      shaders::WeightedCubeShadowLookup weighted{fs, weight};
      drawReceivers(pass, accum, add, weighted);
    }
  }
  pass.log.count("dark_samples_skipped", skipped);
  pass.log.end({{"accumulation", &accum, nullptr}});

  pass.log.begin("resolve");
  raster::Texture source = raster::Texture::tex2D(accum);
  shaders::CopyTexel copy;
  copy.source = &source;
  drawReceivers(pass, pass.visibility, raster::PipelineState{}, copy);  // receivers only
  pass.log.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
