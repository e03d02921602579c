#include "tests/support/random_triangles.hpp"

#include <bit>

namespace testing_support {

uint32_t Pcg32::next() {
  const uint64_t old = state_;
  state_ = old * 6364136223846793005ull + 1442695040888963407ull;
  const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
  const uint32_t rot = static_cast<uint32_t>(old >> 59u);
  return std::rotr(xorshifted, static_cast<int>(rot));
}

int64_t Pcg32::range(int64_t lo, int64_t hi) {
  const uint64_t span = static_cast<uint64_t>(hi - lo) + 1;
  const uint64_t r = (static_cast<uint64_t>(next()) << 32) | next();
  return lo + static_cast<int64_t>(r % span);
}

float Pcg32::fixedCoord(float lo, float hi) {
  return static_cast<float>(
             range(static_cast<int64_t>(lo * 256.0f), static_cast<int64_t>(hi * 256.0f))) /
         256.0f;
}

std::string toString(TriangleKind kind) {
  switch (kind) {
    case TriangleKind::General:
      return "General";
    case TriangleKind::Slivers:
      return "Slivers";
    case TriangleKind::Tiny:
      return "Tiny";
    case TriangleKind::Huge:
      return "Huge";
    case TriangleKind::PixelCenters:
      return "PixelCenters";
    case TriangleKind::SharedEdges:
      return "SharedEdges";
    case TriangleKind::Unsnapped:
      return "Unsnapped";
  }
  return "?";
}

glm::vec4 windowToClip(glm::vec2 p, float z, float w, int width, int height) {
  const float nx = p.x * (2.0f / static_cast<float>(width)) - 1.0f;
  const float ny = 1.0f - p.y * (2.0f / static_cast<float>(height));
  return {nx * w, ny * w, z * w, w};
}

TriangleSet randomTriangles(TriangleKind kind, uint64_t seed, int width, int height, int count) {
  Pcg32 rng(seed);
  TriangleSet set;
  const float W = static_cast<float>(width), H = static_cast<float>(height);
  auto z = [&] { return static_cast<float>(rng.range(-1000, 1000)) / 1024.0f; };
  auto push = [&](glm::vec2 p) {
    set.indices.push_back(static_cast<uint32_t>(set.clip.size()));
    set.clip.push_back(windowToClip(p, z(), 1.0f, width, height));
  };
  if (kind == TriangleKind::SharedEdges) {
    // A jittered grid of quads, each split along a random diagonal: every
    // interior edge is shared by exactly two triangles.
    const int n = 12;
    std::vector<glm::vec2> grid;
    std::vector<float> depth;
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        const float cx = W * static_cast<float>(i) / n, cy = H * static_cast<float>(j) / n;
        const float jx = (i == 0 || i == n) ? 0.0f : rng.fixedCoord(-0.3f * W / n, 0.3f * W / n);
        const float jy = (j == 0 || j == n) ? 0.0f : rng.fixedCoord(-0.3f * H / n, 0.3f * H / n);
        grid.emplace_back(cx + jx, cy + jy);
        set.clip.push_back(windowToClip(grid.back(), z(), 1.0f, width, height));
      }
    }
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
        if (rng.next() & 1) {
          set.indices.insert(set.indices.end(), {a, b, d, a, d, c});
        } else {
          set.indices.insert(set.indices.end(), {a, b, c, b, d, c});
        }
      }
    }
    return set;
  }
  for (int t = 0; t < count; ++t) {
    switch (kind) {
      case TriangleKind::General:
        for (int k = 0; k < 3; ++k)
          push({rng.fixedCoord(-0.25f * W, 1.25f * W), rng.fixedCoord(-0.25f * H, 1.25f * H)});
        break;
      case TriangleKind::Slivers: {
        const glm::vec2 a(rng.fixedCoord(0, W), rng.fixedCoord(0, H));
        const glm::vec2 b(rng.fixedCoord(0, W), rng.fixedCoord(0, H));
        const float s = static_cast<float>(rng.range(1, 64)) / 256.0f;
        const glm::vec2 c = a + (b - a) * (static_cast<float>(rng.range(0, 256)) / 256.0f) +
                            glm::vec2(rng.range(0, 1) ? s : -s, rng.range(0, 1) ? s : 0.0f);
        push(a), push(b), push(c);
        break;
      }
      case TriangleKind::Tiny: {
        const glm::vec2 o(rng.fixedCoord(0, W), rng.fixedCoord(0, H));
        for (int k = 0; k < 3; ++k)
          push(o + glm::vec2(rng.fixedCoord(-1.5f, 1.5f), rng.fixedCoord(-1.5f, 1.5f)));
        break;
      }
      case TriangleKind::Huge:
        for (int k = 0; k < 3; ++k)
          push({rng.fixedCoord(-8 * W, 9 * W), rng.fixedCoord(-8 * H, 9 * H)});
        break;
      case TriangleKind::PixelCenters:
        for (int k = 0; k < 3; ++k) {
          push({static_cast<float>(rng.range(-4, width + 4)) + 0.5f,
                static_cast<float>(rng.range(-4, height + 4)) + 0.5f});
        }
        break;
      case TriangleKind::Unsnapped:
        for (int k = 0; k < 3; ++k) {
          const float fx = static_cast<float>(rng.next()) / 4294967296.0f;
          const float fy = static_cast<float>(rng.next()) / 4294967296.0f;
          push({fx * 1.2f * W - 0.1f * W, fy * 1.2f * H - 0.1f * H});
        }
        break;
      case TriangleKind::SharedEdges:
        break;
    }
  }
  return set;
}

}  // namespace testing_support
