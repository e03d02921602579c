// flood04's exact twin (arithmetic=exact): the same algorithm as the
// emulated passes, per pixel on the CPU in double, so that the error splits
// into precision (emulated against the twin) and algorithm (the twin
// against the ray-traced reference). The same cube shadow maps (their depth
// is the algorithm's); each covered texel's occluder point unprojected from
// its centre and stored depth in double; the same silhouette rule; each
// pixel's exact surface point in the enlarged image (surface_ids.hpp)
// classified by the same comparison in double; the same boundary rule and
// flood order; V from the analytic cap with deterministicAtan2; no buffer
// rounds anything.
#pragma once

#include "pipeline/frame/technique.hpp"
#include "pipeline/techniques/flood04/flood_options.hpp"

namespace pipeline {

// Writes V on pass.visibility; counts what it did.
void flood04ExactTwin(VisibilityPass& pass, const FloodOptions& options, double radius);

}  // namespace pipeline
