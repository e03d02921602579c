// ssoc07's exact twin: the same silhouettes and shadow maps, the distortion
// maps rasterized on the CPU in double (every texel centre of each quad's
// bounds judged by the same rule, the nearest region kept, no format
// rounding), and the same lookups and chain per pixel in double at the
// exact surface points (shaders_cpp/ssoc07/ssoc_distortion.hpp). Its V
// against the emulated one is the precision error; against the reference,
// the algorithm's.
#pragma once

#include <vector>

#include "pipeline/frame/technique.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/techniques/ssoc07/distortion_edges.hpp"
#include "pipeline/techniques/ssoc07/ssoc_options.hpp"

namespace pipeline {

// `scene`: every object's depth, for z_far (the emulated passes' maps).
void ssoc07ExactTwin(VisibilityPass& pass, const SsocOptions& options, const CubeShadowMaps& maps,
                     const CubeShadowMaps& scene, const std::vector<WorldEdge>& edges,
                     double radius);

}  // namespace pipeline
