#include "pipeline/geometry/wedge_bounds.hpp"

#include <limits>

#include <glm/common.hpp>

namespace pipeline {

WedgeBounds receiverBounds(const Scene& scene) {
  WedgeBounds b{glm::dvec3(std::numeric_limits<double>::max()),
                glm::dvec3(std::numeric_limits<double>::lowest())};
  for (const SceneObject& o : scene.objects) {
    if (!o.receives) continue;
    for (const glm::vec3& p : o.mesh.positions) {
      b.lo = glm::min(b.lo, glm::dvec3(p));
      b.hi = glm::max(b.hi, glm::dvec3(p));
    }
  }
  if (b.lo.x > b.hi.x) return {glm::dvec3(0.0), glm::dvec3(0.0)};
  const glm::dvec3 margin = 0.01 * (b.hi - b.lo) + glm::dvec3(1e-3);
  return {b.lo - margin, b.hi + margin};
}

WedgeBounds wedgeBounds(const Scene& scene, const glm::dvec3& light) {
  WedgeBounds b{light, light};
  auto grow = [&](const glm::dvec3& p) {
    b.lo = glm::min(b.lo, p);
    b.hi = glm::max(b.hi, p);
  };
  grow(scene.camera.eye);
  for (const SceneObject& o : scene.objects)
    for (const glm::vec3& p : o.mesh.positions)
      grow(glm::dvec3(p));
  const glm::dvec3 margin = 0.01 * (b.hi - b.lo) + glm::dvec3(1e-3);
  return {b.lo - margin, b.hi + margin};
}

}  // namespace pipeline
