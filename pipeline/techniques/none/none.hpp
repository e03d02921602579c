// `none`: V = 1 everywhere, no pass at all. The lighting alone: the
// reference point every shadow technique's image differs from, and the
// floor of the run-time table.
#pragma once

#include "pipeline/frame/technique.hpp"

namespace pipeline {

class NoShadows final : public Technique {
 public:
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;
};

}  // namespace pipeline
