// `wedge02`: penumbra wedges (Akenine-Möller & Assarsson, EGWR 2002). The
// light is a sphere (a rect light is taken as the sphere of equal area:
// r = sqrt(4 |half_u x half_v| / pi)). Passes: the prepass depth copied to
// an R32F texture; every caster's wedges (penumbra_wedges.hpp) drawn front faces only
// with depth LESS, writes off, depth clamp, into the light-intensity (LI)
// buffer cleared to k, each fragment adding k (s(p_i) - s(p_f))
// (shaders_cpp/wedge02/penumbra_wedge.hpp): R16_SINT rounded per fragment with
// saturating blends as the paper's signed 16-bit buffer, or float32
// unrounded (the exact variant); then V = clamp(LI, 0, k) / k on the
// receivers. As in the paper, the wedges carry the umbra too: a ray that
// crosses a whole wedge, front plane to back plane, adds -k. A point light
// (radius 0) gives hard shadow volumes, as the paper notes.
#pragma once

#include "pipeline/frame/technique.hpp"

namespace pipeline {

class PenumbraWedges2002 final : public Technique {
 public:
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;
  // The resolve's clamp(LI, 0, k) and the twin's clamp(LI, 0, 1).
  std::vector<ClampCounter> clampCounters() const override {
    return {{"li_below_zero", ClampCounter::Finds::BelowZero},
            {"li_above_k", ClampCounter::Finds::AboveOne},
            {"li_not_finite", ClampCounter::Finds::NotFinite}};
  }
};

}  // namespace pipeline
