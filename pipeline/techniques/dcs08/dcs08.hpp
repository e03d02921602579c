// `dcs08`: depth-complexity sampling (Forest, Barthe & Paulin, Eurographics
// 2008). Every receiver pixel keeps one counter per light sample, the number
// of occluders between it and the sample, packed several to a float32
// channel (packing.hpp's FloatCounters) over up to 8 RGBA32F targets.
// Passes per light: the receivers' world positions (RGBA32F); the hard
// shadow volumes from the light centre into the stencil
// (passes/shadow_volumes.hpp), whose largest count over the receivers picks
// the counter base (or the `base` parameter does); every counter set to the
// stencil's count in one multiply (the stencil read as a texture); the
// wedges of the light's potential silhouette edges (dcs_edges.hpp), every
// outer half before every inner half (the slides' order, which keeps a
// silhouette-from-c edge's additions before its subtractions; with float32
// channels the integer sums are exact in any order below 2^24), each half
// culled by ssv03's two-pass stencil test, its program adding
// +-W to exactly the samples the edge covers as seen from the fragment
// (shaders_cpp/dcs08: tested one by one, or through the slides' sector cube
// map and line table); V = 1 - (1/N) sum_i Sat(D_i), a textured rect
// light's samples weighted by the emission under each; semi-opaque casters
// count their opacity in whole units (opacity_units.hpp), their volumes
// drawn once a unit and their edges adding W times their units, Sat(D) =
// min(D, levels) / levels. The `exact` twin
// (dcs08_exact.hpp) runs the same algorithm per pixel in double.
#pragma once

#include "pipeline/frame/technique.hpp"

namespace pipeline {

class DepthComplexitySampling2008 final : public Technique {
 public:
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;
  bool weighsEmission() const override { return true; }
  bool sumsOpacity() const override { return true; }
  bool samplesDiskLights() const override { return true; }
};

}  // namespace pipeline
