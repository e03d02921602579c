// Deterministic random triangle sets for the coverage tests and the llvmpipe
// cross-check: general, slivers, tiny, huge, on pixel centres, shared-edge
// meshes. Positions are made in window space (top-left origin) and handed out
// in clip space with w = 1 (or a power-of-two w, which keeps them exact).
// The generator is a fixed PCG, not std:: distributions, whose output is
// implementation-defined.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace testing_support {

class Pcg32 {
 public:
  explicit Pcg32(uint64_t seed) : state_(seed * 6364136223846793005ull + 1442695040888963407ull) {}
  uint32_t next();
  // Uniform integer in [lo, hi] (hi - lo < 2^32).
  int64_t range(int64_t lo, int64_t hi);
  // Multiple of 1/256 in [lo, hi] pixels.
  float fixedCoord(float lo, float hi);

 private:
  uint64_t state_;
};

enum class TriangleKind { General, Slivers, Tiny, Huge, PixelCenters, SharedEdges, Unsnapped };
std::string toString(TriangleKind kind);

struct TriangleSet {
  std::vector<glm::vec4> clip;    // clip-space positions
  std::vector<uint32_t> indices;  // triangle list
};

// Window (top-left, +y down) to clip with w: exact for multiples of 1/256 when
// width and height are powers of two.
glm::vec4 windowToClip(glm::vec2 window, float z, float w, int width, int height);

TriangleSet randomTriangles(TriangleKind kind, uint64_t seed, int width, int height, int count);

}  // namespace testing_support
