#include "pipeline/techniques/hard_sm/hard_sm.hpp"

#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/passes/receivers.hpp"

namespace pipeline {

const TechniqueInfo& ShadowMaps::info() const {
  static const TechniqueInfo kHard{"hard-sm",
                                   "shadow map from the light centre (cube), one comparison",
                                   "baseline (Williams 1978)", cubeShadowMapParams()};
  static const TechniqueInfo kPcf = [] {
    TechniqueInfo t{"pcf", "percentage-closer filtered shadow map (cube), k x k comparisons",
                    "baseline (Reeves, Salesin & Cook 1987)", cubeShadowMapParams()};
    t.params.push_back({"kernel",
                        ParamSpec::Type::Int,
                        5,
                        1,
                        31,
                        {},
                        "k: the k x k comparisons averaged (an even k counts as k + 1)"});
    return t;
  }();
  return pcf_ ? kPcf : kHard;
}

void ShadowMaps::computeVisibility(VisibilityPass& pass) const {
  const glm::dvec3 light = pass.scene.lights[pass.light].center;
  const int size = pass.params.integer("map_size");
  const raster::DepthFormat format = depthFormatParam(pass.params);
  pass.log.begin("shadow maps");
  const CubeShadowMaps maps =
      renderCubeShadowMaps(pass, light, size, format, pass.params.integer("constant_bias"),
                           static_cast<float>(pass.params.number("slope_bias")));
  std::vector<NamedBuffer> dumps;
  for (int f = 0; f < 6; ++f)
    dumps.push_back({"face" + std::to_string(f), nullptr, maps.faces[f].get()});
  pass.log.end(dumps);

  pass.log.begin(pcf_ ? "pcf lookup" : "shadow lookup");
  std::vector<raster::Texture> textures;
  const shaders::CubeShadowLookup fs =
      cubeShadowLookup(maps, light, pcf_ ? pass.params.integer("kernel") | 1 : 1, textures);
  drawReceivers(pass, pass.visibility, raster::PipelineState{}, fs);
  pass.log.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
