// wedge02's exact twin (arithmetic=exact): the same algorithm as the
// emulated passes, per pixel on the CPU in double, so that the error splits
// into precision (emulated against the twin) and algorithm (the twin
// against the ray-traced reference). The same wedges (penumbra_wedges.hpp:
// the same silhouettes, planes, sides and acute-vertex wedges, the same
// bounds), the same program (penumbra_wedge.hpp's wedgeValue, instantiated
// in double: eq. 2-3, the entry and exit planes, the shared sides skipped
// or evaluated, the falloff), run for every wedge at every receiver pixel,
// with the exact eye ray and the pixel centre's exact surface point
// (surface_ids.hpp) instead of a float unprojection of the D24 depth, and
// LI summed in double in units of k (no per-fragment rounding, no 8- or
// 16-bit buffer, no saturation or wrap). umbra=wedges: LI starts at 1;
// umbra=hard: at 1 where the hard volume count (volume_counts.hpp) is 0.
// V = clamp(LI, 0, 1).
#pragma once

#include "pipeline/frame/technique.hpp"
#include "pipeline/techniques/wedge02/penumbra_wedges.hpp"

namespace pipeline {

struct WedgeTwinOptions {
  WedgeOptions geometry;
  bool smooth = false, skip_shared = true, relative = false;
  bool single_division = true;
};

// Writes V on the receiver pixels of pass.visibility for the sphere light
// (c, r); counts what it did.
void wedge02ExactTwin(VisibilityPass& pass, const glm::dvec3& c, double r,
                      const WedgeTwinOptions& options);

}  // namespace pipeline
