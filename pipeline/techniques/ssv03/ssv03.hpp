// `ssv03`: the optimized soft shadow volume algorithm (Assarsson, Dougherty,
// Mounier & Akenine-Möller, Graphics Hardware 2003). Passes per light: the
// receivers' world positions into an RGBA16F texture (the paper's) or
// RGBA32F; the hard shadow volumes from the light centre
// (passes/shadow_volumes.hpp's geometry) counted into a pair of targets, each face entering a
// volume in front of the receiver adding the whole light to the outer target and each face leaving
// one to the inner target; every silhouette edge's wedge (ssv_wedges.hpp, cut from the receivers'
// box) as its two halves, the inner one into the inner target and the outer one into the outer
// target, each half culled by the paper's two-pass stencil test (its front faces set stencil 1
// where they lie in front of the receiver, its back faces run the program where stencil is 1 and
// they lie behind it, and clear it again) so only receivers inside the half are shaded; the program
// (shaders_cpp/ssv03/soft_shadow_volume.hpp) adds the edge's term, analytic in
// float or through the paper's tables; the targets are the paper's
// carry-packed RGBA8 (channels x (8 - carry_bits) data bits, carries above
// them) or float32; V = 1 + (inner - outer) / max on the receivers. With
// `overlap=approximate` each silhouette loop runs alone and the loops'
// covers merge as max + min / 2 (section 5.1); a rect light can be split
// into n x n smaller ones (`split`, section 5.2; V averaged). A textured
// rect light's term is its emission beyond the edge (exact, or the paper's
// 4D coverage table for `lut`); split parts are weighted by their share of
// the emission and the parts that emit nothing are skipped.
#pragma once

#include "pipeline/frame/technique.hpp"

namespace pipeline {

class SoftShadowVolumes2003 final : public Technique {
 public:
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;
  bool weighsEmission() const override { return true; }
  // The resolve's clamp(1 + (inner - outer) / max, 0, 1), and the twin's.
  std::vector<ClampCounter> clampCounters() const override {
    return {{"v_below_zero", ClampCounter::Finds::BelowZero},
            {"v_above_one", ClampCounter::Finds::AboveOne},
            {"v_not_finite", ClampCounter::Finds::NotFinite}};
  }
};

}  // namespace pipeline
