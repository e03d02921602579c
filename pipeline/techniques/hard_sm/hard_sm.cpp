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
    t.params.push_back(param::integer(
        "kernel", 1, 31, 5, "k: the k x k comparisons averaged (an even k counts as k + 1)"));
    return t;
  }();
  return pcf_ ? kPcf : kHard;
}

void ShadowMaps::computeVisibility(VisibilityPass& pass) const {
  const CubeShadowMapOptions options = CubeShadowMapOptions::parse(pass.params);
  const int kernel = pcf_ ? pass.params.integer("kernel") | 1 : 1;
  const glm::dvec3 light = pass.scene.lights[pass.light].center;

  PassScope maps_pass(pass.log, "shadow maps");
  const CubeShadowMaps maps = renderCubeShadowMaps(pass, light, options);
  std::vector<NamedBuffer> dumps;
  dumps.reserve(maps.faces.size());
  for (int f = 0; f < 6; ++f)
    dumps.push_back({"face" + std::to_string(f), nullptr, maps.faces[f].get()});
  maps_pass.end(dumps);

  PassScope lookup(pass.log, pcf_ ? "pcf lookup" : "shadow lookup");
  std::vector<raster::Texture> textures;
  const shaders::CubeShadowLookup fs = cubeShadowLookup(maps, light, kernel, textures);
  drawReceivers(pass, pass.visibility, raster::PipelineState{}, fs);
  lookup.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
