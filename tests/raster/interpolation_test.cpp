// Perspective-correct interpolation of varyings against a double-precision
// model of the same rule on the snapped vertices (docs/precision.md, "Varyings").
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <utility>

#include "raster/fixed_point.hpp"
#include "tests/support/raster_draw_helpers.hpp"

namespace {

struct Capture {
  static constexpr raster::FragmentTraits traits{.varyings = 2};
  float* out;  // 2 floats per pixel
  int width;
  void operator()(const raster::FragmentInput<2>& in, raster::FragmentOutput<0>&) const {
    out[(in.y * width + in.x) * 2] = in.varyings[0];
    out[(in.y * width + in.x) * 2 + 1] = in.varyings[1];
  }
};

struct Vert {
  glm::vec4 clip;
  float u, v;
};
struct VertProgram {
  raster::VertexOutput<2> operator()(const Vert& v) const { return {v.clip, {v.u, v.v}}; }
};

TEST(Interpolation, PerspectiveCorrectAgainstDoubleModel) {
  const int w = 128, h = 128;
  testing_support::Pcg32 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vert> tri;
    for (int k = 0; k < 3; ++k) {
      const float wc = 0.5f + static_cast<float>(rng.range(0, 4096)) / 512.0f;  // w in [0.5, 8.5]
      const glm::vec2 win(static_cast<float>(rng.range(0, w * 256)) / 256.0f,
                          static_cast<float>(rng.range(0, h * 256)) / 256.0f);
      tri.push_back({testing_support::windowToClip(win, 0.0f, wc, w, h),
                     static_cast<float>(rng.range(-1000, 1000)) / 10.0f,
                     static_cast<float>(rng.range(0, 1000)) / 1000.0f});
    }
    std::vector<float> got(static_cast<size_t>(w) * h * 2, NAN);
    testing_support::Target t(w, h);
    raster::Device device({.threads = 1});
    device.draw(t.fb, raster::PipelineState{}, std::span<const Vert>(tri), VertProgram{},
                Capture{got.data(), w});

    // Model: screen barycentrics from the snapped positions, weighted by 1/w.
    double X[3], Y[3], Q[3];
    for (int k = 0; k < 3; ++k) {
      const glm::vec4 c = tri[k].clip;
      X[k] = static_cast<double>(raster::snapToFixed((c.x / c.w) * (w / 2.0f) + w / 2.0f)) / 256.0;
      Y[k] = static_cast<double>(raster::snapToFixed((c.y / c.w) * (-h / 2.0f) + h / 2.0f)) / 256.0;
      Q[k] = 1.0 / c.w;
    }
    const double area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
    size_t checked = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float gu = got[(y * w + x) * 2];
        if (std::isnan(gu)) continue;
        const double px = x + 0.5, py = y + 0.5;
        double b[3];
        for (int k = 0; k < 3; ++k) {
          const int i = (k + 1) % 3, j = (k + 2) % 3;
          b[k] = ((X[j] - X[i]) * (py - Y[i]) - (Y[j] - Y[i]) * (px - X[i])) / area;
        }
        const double s = b[0] * Q[0] + b[1] * Q[1] + b[2] * Q[2];
        const double u =
            (b[0] * Q[0] * tri[0].u + b[1] * Q[1] * tri[1].u + b[2] * Q[2] * tri[2].u) / s;
        const double v =
            (b[0] * Q[0] * tri[0].v + b[1] * Q[1] * tri[1].v + b[2] * Q[2] * tri[2].v) / s;
        // Float evaluation a0 + p1 d1 + p2 d2: a few ulps of the largest term.
        EXPECT_NEAR(gu, u, 2e-5 * 100.0) << "trial " << trial << " pixel " << x << "," << y;
        EXPECT_NEAR(got[(y * w + x) * 2 + 1], v, 2e-6)
            << "trial " << trial << " pixel " << x << "," << y;
        ++checked;
      }
    }
    EXPECT_GT(checked, 0u);
  }
}

// The rule of docs/precision.md section 8 evaluated here from the snapped
// vertices, operation by operation, must give every fragment's varyings bit
// for bit: the edge values at the pixel centre as integers, w_k =
// (e_k fl(1/A)) q_k in double, p_k = (float)(w_k / ((w_0 + w_1) + w_2)), v =
// (a0 + p1 d1) + p2 d2 in float with d_k = fl(a_k - a0), the vertices in
// setup's order (v1 and v2 swapped when the snapped area is negative). The
// same pixels evaluated as a0 (1 - p1 - p2) + a1 p1 + a2 p2 differ at many
// of them: the test sees the order of the operations, not only their value.
TEST(Interpolation, PerspectiveCorrectRoundingIsTheRuleBitForBit) {
  const int w = 64, h = 64;
  testing_support::Pcg32 rng(11);
  size_t checked = 0, mismatched = 0, other_order = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Vert> tri;
    for (int k = 0; k < 3; ++k) {
      const float wc = 0.5f + static_cast<float>(rng.range(0, 4096)) / 512.0f;
      const glm::vec2 win(static_cast<float>(rng.range(0, w * 256)) / 256.0f,
                          static_cast<float>(rng.range(0, h * 256)) / 256.0f);
      tri.push_back({testing_support::windowToClip(win, 0.0f, wc, w, h),
                     static_cast<float>(rng.range(-100000, 100000)) / 937.0f,
                     static_cast<float>(rng.range(0, 1000)) / 1000.0f});
    }
    std::vector<float> got(static_cast<size_t>(w) * h * 2, NAN);
    testing_support::Target t(w, h);
    raster::Device device({.threads = 1});
    raster::PipelineState s;
    s.rasterizer.cull = raster::CullMode::None;
    device.draw(t.fb, s, std::span<const Vert>(tri), VertProgram{}, Capture{got.data(), w});
    int64_t X[3], Y[3];
    float q[3], a[3][2];
    for (int k = 0; k < 3; ++k) {
      const glm::vec4 c = tri[k].clip;
      X[k] = raster::snapToFixed((c.x / c.w) * (w / 2.0f) + w / 2.0f);
      Y[k] = raster::snapToFixed((c.y / c.w) * (-h / 2.0f) + h / 2.0f);
      q[k] = 1.0f / c.w;
      a[k][0] = tri[k].u;
      a[k][1] = tri[k].v;
    }
    int order[3] = {0, 1, 2};
    int64_t area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
    if (area2 == 0) continue;
    if (area2 < 0) {
      std::swap(order[1], order[2]);
      area2 = -area2;
    }
    const double inv_area2 = 1.0 / static_cast<double>(area2);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const size_t at = (static_cast<size_t>(y) * w + x) * 2;
        if (std::isnan(got[at])) continue;
        const int64_t px = x * 256 + 128, py = y * 256 + 128;
        double wk[3];
        for (int k = 0; k < 3; ++k) {
          const int i = order[(k + 1) % 3], j = order[(k + 2) % 3];
          const int64_t e = (X[j] - X[i]) * (py - Y[i]) - (Y[j] - Y[i]) * (px - X[i]);
          wk[k] = static_cast<double>(e) * inv_area2 * static_cast<double>(q[order[k]]);
        }
        const double sum = wk[0] + wk[1] + wk[2];
        const float p1 = static_cast<float>(wk[1] / sum), p2 = static_cast<float>(wk[2] / sum);
        for (int c = 0; c < 2; ++c) {
          const float a0 = a[order[0]][c], a1 = a[order[1]][c], a2 = a[order[2]][c];
          const float v = a0 + p1 * (a1 - a0) + p2 * (a2 - a0);
          mismatched += std::bit_cast<uint32_t>(v) != std::bit_cast<uint32_t>(got[at + c]);
          other_order += a0 * (1.0f - p1 - p2) + a1 * p1 + a2 * p2 != got[at + c];
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 20000u);
  EXPECT_EQ(mismatched, 0u) << "of " << checked;
  EXPECT_GT(other_order, checked / 10) << "of " << checked;
}

TEST(Interpolation, AffineWhenWIsConstant) {
  // Equal w: p_k are the screen barycentrics; a varying linear in x is exact
  // at pixel centres whose barycentrics are dyadic.
  const int w = 16, h = 16;
  std::vector<Vert> tri = {{testing_support::windowToClip({0, 0}, 0, 2, w, h), 0.0f, 0.0f},
                           {testing_support::windowToClip({16, 0}, 0, 2, w, h), 16.0f, 0.0f},
                           {testing_support::windowToClip({0, 16}, 0, 2, w, h), 0.0f, 16.0f}};
  std::vector<float> got(static_cast<size_t>(w) * h * 2, NAN);
  testing_support::Target t(w, h);
  raster::Device device({.threads = 1});
  device.draw(t.fb, raster::PipelineState{}, std::span<const Vert>(tri), VertProgram{},
              Capture{got.data(), w});
  EXPECT_EQ(got[(3 * w + 5) * 2], 5.5f);
  EXPECT_EQ(got[(3 * w + 5) * 2 + 1], 3.5f);
}

}  // namespace
