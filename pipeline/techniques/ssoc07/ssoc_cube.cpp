#include "pipeline/techniques/ssoc07/ssoc_cube.hpp"

#include <glm/geometric.hpp>

namespace pipeline {

namespace {

// fwd + u right + v up has clip coordinates (u, v, ., 1) relative to the
// light: right = row 0 / |row 0|^2, up = row 1 / |row 1|^2, fwd = row 3 of
// the view-projection's 3x3 part (the rows of a rotation, scaled by the
// projection's cot(45 degrees)).
template <class Cube>
void fillDirections(const CubeShadowMaps& maps, Cube& cube) {
  using V = typename decltype(cube.fwd)::value_type;
  for (int f = 0; f < 6; ++f) {
    const Mat4& m = maps.view_projections[f];
    const auto row = [&](int r) { return glm::dvec3(m[r], m[4 + r], m[8 + r]); };
    const glm::dvec3 r0 = row(0), r1 = row(1);
    cube.right[f] = V(r0 / glm::dot(r0, r0));
    cube.up[f] = V(r1 / glm::dot(r1, r1));
    cube.fwd[f] = V(row(3));
  }
  cube.size = maps.size;
}

}  // namespace

shaders::SsocCubeF floatCube(const CubeShadowMaps& maps) {
  shaders::SsocCubeF cube;
  cube.matrix = maps.matrices;
  fillDirections(maps, cube);
  return cube;
}

SsocCubeD doubleCube(const CubeShadowMaps& maps) {
  SsocCubeD cube;
  cube.matrix = maps.view_projections;
  fillDirections(maps, cube);
  return cube;
}

}  // namespace pipeline
