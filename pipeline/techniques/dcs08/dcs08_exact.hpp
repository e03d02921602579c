// dcs08's exact twin (arithmetic=exact): the same algorithm as the emulated
// passes, per pixel on the CPU in double, so that the error splits into
// precision (emulated against the twin) and algorithm (the twin against the
// ray-traced reference). The receiver point is the pixel centre's ray on its
// triangle (surface_ids.hpp), lifted along it as the emulated positions
// are; the centre's count is volume_counts.hpp's
// (the eye's own count plus the signed crossings of eye -> P with the
// silhouette quads from the centre), as the stencil counts it; the same
// potential silhouette edges and wedges (dcs_edges.hpp), a point inside a
// wedge when its planes say so in double; the same projection and coverage
// test (edge_samples.hpp) in double against the exact-float sample pattern
// (never bytes, never the tables); integer counters that cannot carry,
// borrow or round; semi-opaque casters counted in the same opacity units
// (opacity_units.hpp) as the emulation.
#pragma once

#include "pipeline/frame/technique.hpp"
#include "pipeline/geometry/sample_pattern.hpp"
#include "pipeline/techniques/dcs08/opacity_units.hpp"
#include "pipeline/techniques/ssv03/ssv_wedges.hpp"

namespace pipeline {

struct DcsTwinOptions {
  SoftShadowWedgeOptions wedges;
  double lift = 0.0;        // as the emulated positions: towards the eye along its ray
  bool interleave = false;  // the interleave filter over V, in double at the lifted points
  bool per_sample = false;  // per-sample lighting into *pass.direct, in double
};

// Writes V on the receiver pixels of pass.visibility; counts what it did.
void dcs08ExactTwin(VisibilityPass& pass, const SamplePattern& pattern, const OpacityUnits& opacity,
                    const DcsTwinOptions& options);

}  // namespace pipeline
