// A minimal Wavefront OBJ reader that keeps the file's vertex and face order
// (Draco's reader reorders): `v x y z` and triangular `f i j k` lines
// (1-based, /vt/vn parts ignored). The scene generator reads the source
// meshes in data/sources with it; scenes load meshes through Draco
// (mesh_io.hpp). Errors say the file and line.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/mesh/mesh.hpp"

namespace pipeline {

// Throws std::runtime_error("FILE:LINE: what") on bad input. The decimal
// coordinates as doubles (before rounding to float) go to exact_positions
// when given: SCENE.md normalises the bunny from them.
TriangleMesh readObj(const std::string& path, std::vector<glm::dvec3>* exact_positions = nullptr);

}  // namespace pipeline
