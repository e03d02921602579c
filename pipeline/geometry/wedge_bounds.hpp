// The boxes wedge solids are cut from (convex_solid.hpp's WedgeBounds), in
// double: the whole scene's with the eye and the light (wedge02), or the
// receivers' only (ssv03, whose programs read receiver points alone).
#pragma once

#include <glm/vec3.hpp>

#include "pipeline/geometry/convex_solid.hpp"
#include "pipeline/scene/scene.hpp"

namespace pipeline {

// The axis-aligned box of the scene's vertices, the eye and the light
// centre, grown by 1% + 1e-3: every wedge solid is cut from it, so every eye
// ray to a receiver stays inside.
WedgeBounds wedgeBounds(const Scene& scene, const glm::dvec3& light);
// The receiving objects' box, grown the same way: all a wedge has to cover
// when its program only reads receiver points (ssv03).
WedgeBounds receiverBounds(const Scene& scene);

}  // namespace pipeline
