// The full-screen quad of the shading and resolve bench cases: four corners
// of different clip w (so every varying is perspective-correct), the lit
// vertex attributes of shaders::LitVertex, and the same corners as the
// arrays llvmpipe's draw takes.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "shaders_cpp/lighting.hpp"

namespace bench {

struct ShadeQuad {
  std::vector<shaders::LitVertex> vertices;
  std::vector<glm::vec4> clip, world, normal;  // the peer's arrays
  std::vector<uint32_t> indices{0, 1, 2, 0, 2, 3};
  ShadeQuad() {
    const glm::vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    const float w[4] = {1.0f, 1.5f, 2.0f, 1.25f};
    const glm::vec3 normals[4] = {{0.1f, 1, 0}, {-0.1f, 1, 0.1f}, {0, 1, -0.2f}, {0.2f, 0.9f, 0}};
    for (int k = 0; k < 4; ++k) {
      const glm::vec4 c(corners[k].x * w[k], corners[k].y * w[k], 0.5f * w[k], w[k]);
      const glm::vec3 p(2.0f * corners[k].x, 0.0f, -2.0f * corners[k].y);
      vertices.push_back({c, p, normals[k], glm::vec2(0.5f * (corners[k] + 1.0f))});
      clip.push_back(c);
      world.emplace_back(p, 1.0f);
      normal.emplace_back(normals[k], 0.0f);
    }
  }
};

}  // namespace bench
