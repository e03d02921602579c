// dcs08's edges, built on the CPU in double: every caster edge that is a
// silhouette for some point of the light (silhouettes.hpp's potential
// silhouettes, so each sample's count is right, not only the centre's),
// with the planes of its triangles (the program's W) and a bounding wedge
// of its penumbra (ssv_wedges.hpp's, split by the plane through the edge and
// the light centre into an outer half, where the centre sees past the edge,
// and an inner half). An edge that is a silhouette from the centre keeps
// that orientation, so its outer half adds and its inner half subtracts as
// the slides draw them; the others keep the adjacency's a -> b.
#pragma once

#include <vector>

#include <glm/geometric.hpp>

#include "pipeline/frame/technique.hpp"
#include "pipeline/geometry/deterministic_math.hpp"
#include "pipeline/techniques/ssv03/ssv_wedges.hpp"
#include "shaders_cpp/dcs08/depth_complexity.hpp"
#include "shaders_cpp/dcs08/edge_samples.hpp"

namespace pipeline {

struct DcsEdge {
  glm::dvec3 a{0.0}, b{0.0};            // the adjacency's a -> b (the faces' `forward`)
  shaders::DcsEdgeFaces<double> faces;  // unit normals, n . x + d > 0: faces x
  int object = 0;
  SoftShadowWedge wedge;
};

struct DcsEdgeStats {
  uint64_t potential = 0;       // potential silhouette edges
  uint64_t from_centre = 0;     // ... that are silhouettes from the light centre
  uint64_t dropped_radial = 0;  // ... along the direction to the centre: no wedge (a known gap)
  uint64_t through_light = 0;   // wedges that keep the whole bounds
  uint64_t too_many_faces =
      0;  // edges with more triangles than the program tests (the rest ignored)
};

// The scene's light as the wedge builder and as the program (T = float) or
// the twin (T = double) see it.
SoftShadowLight softShadowLight(const Light& l);
template <class T>
shaders::DcsLightT<T> dcsLight(const Light& l) {
  shaders::DcsLightT<T> p;
  p.rect = l.isPlanar();  // a disk has a rect's fixed frame, its pattern in the unit disk
  p.center = glm::vec<3, T>(l.center);
  p.radius = static_cast<T>(l.radius);
  if (p.rect) {
    p.half_u = static_cast<T>(glm::length(l.half_u));
    p.half_v = static_cast<T>(glm::length(l.half_v));
    p.u = glm::vec<3, T>(glm::normalize(l.half_u));
    p.v = glm::vec<3, T>(glm::normalize(l.half_v));
  }
  return p;
}

// The interleave filter's window for this camera and image height: the
// pixel angle 2 tan(fov_y / 2) / height from deterministicSinCos.
template <class T>
shaders::InterleaveWindow<T> interleaveWindow(const Scene& scene, int height) {
  const SinCos sc = deterministicSinCos(degreesToRadians(scene.camera.fov_y_degrees) / 2.0);
  shaders::InterleaveWindow<T> w;
  w.eye = glm::vec<3, T>(scene.camera.eye);
  w.pixel_angle = static_cast<T>(2.0 * sc.sin / sc.cos / height);
  return w;
}

std::vector<DcsEdge> dcsEdges(const VisibilityPass& pass, const SoftShadowLight& light,
                              const WedgeBounds& bounds, const SoftShadowWedgeOptions& options,
                              DcsEdgeStats& stats);

}  // namespace pipeline
