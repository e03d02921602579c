// The cube of ssoc07's lookups (shaders::SsocCube) from the cube shadow
// maps: each face's view-projection and the directions of its NDC, in float
// for the programs and in double for the twin.
#pragma once

#include "pipeline/passes/cube_shadow_maps.hpp"
#include "pipeline/scene/camera.hpp"
#include "shaders_cpp/ssoc07/ssoc_programs.hpp"

namespace pipeline {

using SsocCubeD = shaders::SsocCube<double, std::array<Mat4, 6>>;

shaders::SsocCubeF floatCube(const CubeShadowMaps& maps);
SsocCubeD doubleCube(const CubeShadowMaps& maps);

}  // namespace pipeline
