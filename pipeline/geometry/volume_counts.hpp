// Shadow-volume counts in double, for the exact twins (ssv03_exact.hpp,
// wedge02_exact.hpp): how many of the hard volumes from a point light c
// hold a point p, as the emulated passes count them with the stencil or
// additive targets, without rasterizing: the eye's own count (light-facing
// caster triangles the segment eye -> c leaves a caster through) plus the
// signed crossings of the segment eye -> p with the silhouette quads (+1
// entering a volume, -1 leaving it): z-pass from the eye, corrected for an
// eye in shadow as the auto counting's z-fail is.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/geometry/silhouettes.hpp"
#include "pipeline/scene/scene.hpp"

namespace pipeline {

struct VolumeQuads {
  // Each silhouette quad (to, from, from', to') as two triangles,
  // counter-clockwise seen from outside its volume.
  std::vector<std::array<glm::dvec3, 3>> triangles;
  int eye_count = 0;  // volumes holding the eye (0 for z-pass without the correction)
};

// Whether the segment o -> o + d crosses triangle (a, b, c) at t in (0, 1)
// (Moller-Trumbore in double, edges inclusive).
bool segmentCrossesTriangle(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a,
                            const glm::dvec3& b, const glm::dvec3& c);

// The quads of `edges` from c, their far side `far` away (beyond every
// receiver), once per unit of multiplicity.
void addSilhouetteQuads(const TriangleMesh& mesh, const std::vector<SilhouetteEdge>& edges,
                        const glm::dvec3& c, double far, VolumeQuads& out);

// Every caster's silhouette quads from c and the eye's count: the hard
// volumes a twin counts at P. `adjacency(i)` is object i's edge adjacency;
// `weights`, when given (one per scene object), counts object i's volume
// weights[i] times (dcs08's opacity units), its quads repeated.
VolumeQuads casterVolumeQuads(const Scene& scene,
                              const std::function<const EdgeAdjacency&(size_t)>& adjacency,
                              const glm::dvec3& eye, const glm::dvec3& c, double far,
                              const std::vector<int>& weights = {});

// How many of the casters' volumes from c hold the eye (each weights[i]
// times when weights are given).
int volumesHoldingEye(const Scene& scene, const glm::dvec3& eye, const glm::dvec3& c,
                      const std::vector<int>& weights = {});

// The volume count at p.
int volumeCount(const VolumeQuads& quads, const glm::dvec3& eye, const glm::dvec3& p);

}  // namespace pipeline
