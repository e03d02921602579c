#include "pipeline/techniques/dcs08/opacity_units.hpp"

#include <algorithm>
#include <cmath>

namespace pipeline {

void countOpacityUnits(PassLog& log, const OpacityUnits& units) {
  log.count("opacity_levels", static_cast<uint64_t>(units.levels));
  log.count("casters_rounded_to_transparent", units.transparent);
}

OpacityUnits opacityUnits(const Scene& scene, int levels) {
  OpacityUnits u;
  u.levels = scene.hasSemiOpaqueCaster() ? levels : 1;
  u.largest = 0;
  for (const SceneObject& o : scene.objects) {
    int q = 0;
    if (o.casts) {
      // nearbyint rounds to nearest, ties to even, in the default mode.
      q = static_cast<int>(std::nearbyint(o.opacity * u.levels));
      if (q == 0 && o.opacity > 0.0) ++u.transparent;
      u.largest = std::max(u.largest, q);
    }
    u.units.push_back(q);
  }
  u.largest = std::max(u.largest, 1);
  return u;
}

}  // namespace pipeline
