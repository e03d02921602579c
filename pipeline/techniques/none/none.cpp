#include "pipeline/techniques/none/none.hpp"

namespace pipeline {

const TechniqueInfo& NoShadows::info() const {
  static const TechniqueInfo kInfo{
      "none", "no shadows (V = 1): the lighting alone", "baseline", {}};
  return kInfo;
}

void NoShadows::computeVisibility(VisibilityPass&) const {}  // V stays cleared to 1

}  // namespace pipeline
