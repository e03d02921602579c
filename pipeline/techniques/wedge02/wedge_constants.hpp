// A penumbra wedge (penumbra_wedges.hpp, double) as its fragment program's
// constants in the program's scalar: float for the emulated GPU (the
// reciprocals from the float constants, as the paper precomputes them per
// wedge), double for the exact twin.
#pragma once

#include <glm/geometric.hpp>

#include "pipeline/techniques/wedge02/penumbra_wedges.hpp"
#include "shaders_cpp/wedge02/penumbra_wedge.hpp"

namespace pipeline {

template <class T>
shaders::WedgeConstantsT<T> wedgeConstants(const PenumbraWedge& w) {
  using V3 = glm::vec<3, T>;
  using V4 = glm::vec<4, T>;
  shaders::WedgeConstantsT<T> c;
  const WedgePlane* planes[4] = {&w.front, &w.back, &w.left, &w.right};
  for (int i = 0; i < 4; ++i)
    c.planes[i] = V4(V3(planes[i]->n), static_cast<T>(planes[i]->d));
  c.left_dir = V3(w.left_dir);
  c.right_dir = V3(w.right_dir);
  c.edge_dir = V3(w.edge_dir);
  auto inv = [](const V4& p, const V3& d) {
    const T cosine = p.x * d.x + p.y * d.y + p.z * d.z;
    return cosine != T(0) ? T(1) / cosine : T(0);
  };
  c.inv_front_left = inv(c.planes[0], c.left_dir);
  c.inv_back_left = inv(c.planes[1], c.left_dir);
  c.inv_front_right = inv(c.planes[0], c.right_dir);
  c.inv_back_right = inv(c.planes[1], c.right_dir);
  c.inv_left_edge = inv(c.planes[2], c.edge_dir);
  c.inv_right_edge = inv(c.planes[3], c.edge_dir);
  c.quad = V4(V3(w.quad_normal), static_cast<T>(-glm::dot(w.quad_normal, w.e0)));
  c.left_shared = w.left_shared;
  c.right_shared = w.right_shared;
  return c;
}

}  // namespace pipeline
