#include "pipeline/geometry/sample_pattern.hpp"

#include <string>

#include "pipeline/geometry/deterministic_math.hpp"
#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/scene/input_error.hpp"
#include "shaders_cpp/dcs08/edge_samples.hpp"

namespace pipeline {
namespace {

// PCG32 (O'Neill), as light_samples.cpp's, for the tile.
class Pcg32 {
 public:
  explicit Pcg32(uint64_t seed) : state_(seed * 6364136223846793005ull + 1442695040888963407ull) {}
  uint32_t next() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + 1442695040888963407ull;
    const auto xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }

 private:
  uint64_t state_;
};

// The square's symmetry k (0..7): rotations by k * 90 degrees, then the
// same after a mirror in x.
glm::vec4 squareSymmetry(uint32_t k) {
  static const glm::vec4 kRotations[4] = {
      {1, 0, 0, 1}, {0, -1, 1, 0}, {-1, 0, 0, -1}, {0, 1, -1, 0}};
  glm::vec4 m = kRotations[k & 3u];
  if (k >= 4) m = {-m.x, m.y, -m.z, m.w};
  return m;
}

glm::vec2 rounded(const glm::dvec2& q, bool bytes) {
  if (!bytes) return glm::vec2(q);
  return {shaders::byteCoordinate(shaders::coordinateByte(q.x)),
          shaders::byteCoordinate(shaders::coordinateByte(q.y))};
}

}  // namespace

glm::dvec2 SamplePattern::pointAt(int s, int x, int y) const {
  const glm::dvec2 p(points[static_cast<size_t>(s)]);
  if (tile == 0) return p;
  const int entry = (y % tile) * tile + x % tile;
  const glm::dvec4 m(transforms[static_cast<size_t>(entry)]);
  return {m.x * p.x + m.z * p.y, m.y * p.x + m.w * p.y};
}

SamplePattern samplePattern(LightType type, int n, uint64_t seed, bool byte_positions, int tile) {
  if (n < 1 || n > shaders::kDcsMaxSamples)
    throw InputError("samples: " + std::to_string(n) + " is not in [1, " +
                     std::to_string(shaders::kDcsMaxSamples) + "]");
  SamplePattern p;
  p.disk = type != LightType::Rect;
  p.byte_positions = byte_positions;
  for (const glm::dvec2& u : stratifiedGrid(n, seed)) {
    if (p.disk) {
      const DiskSample d = concentricDisk(u);
      p.points.push_back(rounded({d.r * d.cos, d.r * d.sin}, byte_positions));
    } else {
      p.points.push_back(rounded(2.0 * u - 1.0, byte_positions));
    }
  }
  p.tile = tile;
  Pcg32 rng(seed ^ 0x9e3779b97f4a7c15ull);
  for (int i = 0; i < tile * tile; ++i) {
    const uint32_t r = rng.next();
    if (p.disk) {
      const SinCos sc = deterministicSinCos(2.0 * kPi * (static_cast<double>(r) / 4294967296.0));
      const auto c = static_cast<float>(sc.cos), s = static_cast<float>(sc.sin);
      p.transforms.emplace_back(c, -s, s, c);
    } else {
      p.transforms.push_back(squareSymmetry(r >> 29));
    }
  }
  return p;
}

glm::dvec3 patternWorldPoint(const Light& light, const glm::dvec3& p, const glm::dvec2& q) {
  if (light.isPlanar()) return light.center + q.x * light.half_u + q.y * light.half_v;
  const DiskFrame f = diskFrameFacing(light, p);
  return light.center + light.radius * (q.x * f.t + q.y * f.b);
}

}  // namespace pipeline
