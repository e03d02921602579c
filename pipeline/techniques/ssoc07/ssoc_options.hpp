// ssoc07's parameters, parsed once: the shadow maps', the distortion maps'
// format and count, the eye pass's lookups and chain, and the depth bias of
// the tests at distorted points. Bad values are InputErrors.
#pragma once

#include <vector>

#include "pipeline/frame/technique.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"

namespace pipeline {

struct SsocOptions {
  CubeShadowMapOptions maps;
  raster::ColorFormat map_format = raster::ColorFormat::RGBA32F;
  bool one_map = false;      // inner and outer regions in one map
  bool bilinear = true;      // four evaluations, filtered (the paper's prototype)
  bool oblique = false;      // the light's disk facing each point, not in the image plane
  int chain = 3;             // lookups after the first
  double bias = 0.05;        // relative, at distorted points
  double same_cos = 0.9;     // two texels are one region: normals this close...
  double same_texels = 2.0;  // ...and silhouette points this near (texels)
  bool exact = false;        // the twin

  static std::vector<ParamSpec> specs();
  static SsocOptions parse(const ParamValues& params);
};

}  // namespace pipeline
