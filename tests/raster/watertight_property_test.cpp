// Property tests (rapidcheck): random triangle fans and jittered grids that
// tile a region cover every pixel centre inside it exactly once, whatever the
// vertex positions, and snapping ties round to even.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "raster/fixed_point.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

using testing_support::Target;

// A fan around a centre point: a star-shaped polygon split into triangles
// sharing the centre. No pixel is covered twice, and every pixel centre
// clearly inside the polygon (1/64 pixel from its outline) is covered.
RC_GTEST_PROP(Watertight, FanCoversEachPixelAtMostOnceAndFillsItsInterior, ()) {
  const int n = *rc::gen::inRange(3, 24);
  const int cx = *rc::gen::inRange(24 * 256, 40 * 256), cy = *rc::gen::inRange(24 * 256, 40 * 256);
  // Directions in increasing angle: n points on the perimeter of a square
  // (parameter u in [0, 8) around it), each pushed out by a random radius.
  std::vector<glm::dvec2> ring;
  for (int i = 0; i < n; ++i) {
    const double u = (i + *rc::gen::inRange(0, 90) / 100.0) * 8.0 / n;
    glm::dvec2 d;
    if (u < 2)
      d = {1, -1 + u};
    else if (u < 4)
      d = {1 - (u - 2), 1};
    else if (u < 6)
      d = {-1, 1 - (u - 4)};
    else
      d = {-1 + (u - 6), -1};
    const double r = *rc::gen::inRange(2 * 256, 22 * 256) / std::max(std::abs(d.x), std::abs(d.y));
    ring.emplace_back(std::nearbyint(cx + r * d.x / std::sqrt(2.0)),
                      std::nearbyint(cy + r * d.y / std::sqrt(2.0)));
  }
  const glm::dvec2 centre(cx, cy);
  for (int i = 0; i < n; ++i) {
    const glm::dvec2 a = ring[i] - centre, b = ring[(i + 1) % n] - centre;
    RC_PRE(a.x * b.y - a.y * b.x > 0.0);  // consecutive spokes turn one way: a valid fan
  }
  std::vector<glm::vec2> tris;
  auto win = [](glm::dvec2 p) {
    return glm::vec2(static_cast<float>(p.x / 256.0), static_cast<float>(p.y / 256.0));
  };
  for (int i = 0; i < n; ++i) {
    tris.push_back(win(centre));
    tris.push_back(win(ring[i]));
    tris.push_back(win(ring[(i + 1) % n]));
  }
  Target t(64, 64);
  raster::Device d({.threads = 1});
  testing_support::drawWindow(d, t, testing_support::coverageCountState(), tris);
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      RC_ASSERT(t.ds.stencilAt(x, y) <= 1);
      // Inside the polygon with margin: inside one fan triangle by > 1/64 px.
      const glm::dvec2 p((x + 0.5) * 256.0, (y + 0.5) * 256.0);
      bool inside = false;
      for (int i = 0; i < n && !inside; ++i) {
        const glm::dvec2 v[3] = {centre, ring[i], ring[(i + 1) % n]};
        bool in = true;
        for (int k = 0; k < 3; ++k) {
          const glm::dvec2 a = v[k], b = v[(k + 1) % 3];
          const double e = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
          in &= e > 4.0 * std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y));
        }
        inside = in;
      }
      if (inside) RC_ASSERT(t.ds.stencilAt(x, y) == 1);
    }
  }
}

// A jittered grid of quads, each split along a random diagonal, covering the
// whole target: every pixel is covered exactly once.
RC_GTEST_PROP(Watertight, JitteredGridCoversEveryPixelExactlyOnce, ()) {
  const int n = *rc::gen::inRange(2, 10);
  const int w = 48, h = 40;
  std::vector<glm::vec2> grid;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const int jx = (i == 0 || i == n) ? 0 : *rc::gen::inRange(-100, 101);
      const int jy = (j == 0 || j == n) ? 0 : *rc::gen::inRange(-100, 101);
      grid.emplace_back((static_cast<float>(w * 256 * i / n + jx)) / 256.0f,
                        (static_cast<float>(h * 256 * j / n + jy)) / 256.0f);
    }
  }
  std::vector<glm::vec2> tris;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const glm::vec2 a = grid[j * (n + 1) + i], b = grid[j * (n + 1) + i + 1];
      const glm::vec2 c = grid[(j + 1) * (n + 1) + i], e = grid[(j + 1) * (n + 1) + i + 1];
      if (*rc::gen::arbitrary<bool>()) {
        tris.insert(tris.end(), {a, b, e, a, e, c});
      } else {
        tris.insert(tris.end(), {a, b, c, b, e, c});
      }
    }
  }
  Target t(w, h);
  raster::Device d({.threads = 2, .tile_size = 16});
  testing_support::drawWindow(d, t, testing_support::coverageCountState(), tris);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      RC_ASSERT(t.ds.stencilAt(x, y) == 1);
  }
}

RC_GTEST_PROP(Snapping, TiesRoundToEvenAndOthersToNearest, ()) {
  const int k = *rc::gen::inRange(-(1 << 20), 1 << 20);
  // (k + 0.5) / 256 is exact in float for |k| < 2^22.
  const float tie = (static_cast<float>(k) + 0.5f) / 256.0f;
  const int64_t got = raster::snapToFixed(tie);
  RC_ASSERT(got % 2 == 0);
  RC_ASSERT(got == k || got == k + 1);
  const float off = (static_cast<float>(k) + 0.25f) / 256.0f;
  RC_ASSERT(raster::snapToFixed(off) == k);
}

}  // namespace
