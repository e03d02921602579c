// `flood04`: image-space flood-fill soft shadows (Arvo, Hirvikorpi &
// Tyystjärvi, EG 2004). The light is a sphere (a rect: the sphere of equal
// area). Passes, as the paper's section 4 lists them: cube shadow maps from
// the light's centre that also store each occluder texel's light-space
// coordinates; the map's silhouette texels; the camera pixels classified
// outer or inner by the map, with their own and their occluder's
// coordinates; boundary pixels by the 3x3 Laplacian, verified against the
// map's silhouettes, starting the flood with V through their occluder; then
// flood-fill passes, ping-pong, each unprocessed pixel taking the darkest
// (outer) or brightest (inner) V through its processed neighbours'
// occluders, until no new line meets the light or the pass limit; all of it
// in an image enlarged by a margin (section 3.2), resolved into V. The cost
// follows the penumbra's size in pixels and the passes, not the triangles.
#pragma once

#include "pipeline/frame/technique.hpp"

namespace pipeline {

class FloodFill2004 final : public Technique {
 public:
  const TechniqueInfo& info() const override;
  void computeVisibility(VisibilityPass& pass) const override;
};

}  // namespace pipeline
