// A minimal Wavefront OBJ reader for the meshes in data/meshes: `v x y z` and
// triangular `f i j k` lines (1-based, optional /vt/vn parts ignored).
// Scene loading through Draco replaces it in the scene issue; errors say the
// file and line.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace pipeline {

struct TriangleMesh {
  std::vector<glm::vec3> positions;
  std::vector<std::array<uint32_t, 3>> triangles;
};

// Throws std::runtime_error("FILE:LINE: what") on bad input.
TriangleMesh readObj(const std::string& path);

}  // namespace pipeline
