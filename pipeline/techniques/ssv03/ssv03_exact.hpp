// ssv03's exact twin (arithmetic=exact): the same algorithm as the emulated
// passes, evaluated per pixel on the CPU in double, so that a technique's
// error splits into precision (emulated against the twin) and algorithm
// (the twin against the ray-traced reference). The same silhouettes from
// the light centre, the same wedges (ssv_wedges.hpp, the same bounds), the
// same per-edge term (edge_coverage.hpp / textured_coverage.hpp in double
// with the exact atan2 and the exact emission integral, never the tables),
// the same hard count and the same overlap rule, with none of the GPU's
// rounding: the receiver point is the pixel centre's ray on its triangle
// (surface_ids.hpp), not a half-float interpolation; a point is in a half
// when the half's planes say so in double, not when its rasterized faces
// mark it; the terms add up in double, not as split-table bytes in
// carry-packed RGBA8 targets.
//   summed (the basic algorithm): V = clamp(1 - hard + sum of the inner
//     halves' terms - sum of the outer halves', 0, 1), hard = the eye's
//     count (light-facing caster triangles the segment eye -> c leaves
//     through) + the signed crossings of the segment eye -> P with every
//     caster's silhouette quads (+1 entering a volume);
//   overlap=approximate: per silhouette loop, cover = clamp(its z-pass
//     count + outer terms - inner terms, 0, 1) merged into the total as
//     max(T, c) + min(T, c) / 2 (at most 1), V = 1 - T (the loops counted
//     z-pass from the eye, as the emulated passes do);
//   a split light: the parts' V weighted by their share of the emission.
#pragma once

#include <vector>

#include "pipeline/frame/technique.hpp"
#include "pipeline/techniques/ssv03/ssv_wedges.hpp"
#include "shaders_cpp/ssv03/textured_coverage.hpp"

namespace pipeline {

struct SsvLightPart {
  SoftShadowLight light;
  const shaders::EmissionGrid<double>* emission = nullptr;  // a textured light's grid, or null
  double share = 1.0;                                       // of the light's emission
};

struct SsvTwinOptions {
  SoftShadowWedgeOptions wedges;
  bool receiver_bounds = true;
  bool approximate_overlap = false;
};

// Writes V on the receiver pixels of pass.visibility; counts what it did.
void ssv03ExactTwin(VisibilityPass& pass, const std::vector<SsvLightPart>& parts,
                    const SsvTwinOptions& options);

}  // namespace pipeline
