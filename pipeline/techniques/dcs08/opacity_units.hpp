// dcs08's semi-opaque casters (the slides' "D is computed by summing the
// occluders' percentage of opaqueness instead of their number", with the
// opaqueness domain "discretized and mapped into integers"): each caster's
// opacity becomes q = round(opacity x levels) units (to nearest, ties to
// even), its hard volumes and its edges count q instead of 1, and a
// counter saturates at `levels` units. A scene whose casters are all
// opaque keeps levels = 1, so its counters are the depth complexity itself.
#pragma once

#include <cstdint>
#include <vector>

#include "pipeline/frame/pass_log.hpp"
#include "pipeline/scene/scene.hpp"

namespace pipeline {

struct OpacityUnits {
  int levels = 1;            // the units a counter saturates at (1: every caster opaque)
  std::vector<int> units;    // per scene object: q in [0, levels], 0 for a non-caster
  int largest = 1;           // the largest q of a caster
  uint64_t transparent = 0;  // semi-opaque casters whose opacity rounds to 0 units
};

// `levels` is the discretisation asked for, used only when some caster is
// semi-opaque.
OpacityUnits opacityUnits(const Scene& scene, int levels);

// stats.json's opacity_levels and casters_rounded_to_transparent, into the open pass.
void countOpacityUnits(PassLog& log, const OpacityUnits& units);

}  // namespace pipeline
