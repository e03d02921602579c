// How dcs08 lays N counters out: the base (bits per counter), how many
// RGBA32F targets that takes, and why. The slides pick the layout per frame
// from the largest depth complexity the shadow-volume pass found ("adjust
// the precision and number of counters"); here `auto` takes the smallest
// base (the fewest targets) whose largest counter holds that count plus one
// (a sample can see one occluder more than the centre across a single
// edge; with semi-opaque casters, plus the largest caster's units), among the bases whose N
// counters fit `max_targets`; when none holds it, the largest that fits, and the reason says the
// counters may carry.
#pragma once

#include <string>

#include "shaders_cpp/packing.hpp"

namespace pipeline {

struct CounterLayout {
  shaders::FloatCounters counters;
  int targets = 1;     // RGBA32F targets in use
  std::string reason;  // for stats.json
};

// base: 0 = auto, else 256, 64, 16 or 8. Throws InputError (naming
// "dcs08") when the base is unknown or N counters do not fit max_targets.
// `step`: the most a sample's count can exceed the centre's across one
// edge (1; a semi-opaque scene's largest caster units).
CounterLayout chooseCounterLayout(int samples, int max_targets, int base, int max_hard_count,
                                  int step = 1);

// RGBA32F targets N counters of this layout take.
int targetsFor(int samples, const shaders::FloatCounters& counters);

}  // namespace pipeline
