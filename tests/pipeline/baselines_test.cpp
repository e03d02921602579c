// The classic baselines against each other and against the Embree
// reference: hard-sm agrees with hard-sv away from shadow edges, pcf with a
// 1 x 1 kernel is hard-sm, accum's V is a sum of 1/N steps (and in RGBA8 of
// round(255/N)/255 steps, saturating), and accum is closer to the reference
// than any hard shadow.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "pipeline/buffer_images.hpp"
#include "pipeline/metrics.hpp"
#include "pipeline/reference.hpp"
#include "pipeline/render.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using testing_support::defaultScene;
using testing_support::fnv1a;

std::vector<float> renderV(const std::string& technique,
                           const std::map<std::string, std::string>& set = {}, int size = 96) {
  pipeline::RenderOptions o;
  o.technique = technique;
  o.width = o.height = size;
  o.overrides = set;
  return pipeline::surfaceValues(*pipeline::render(defaultScene(), o).visibility[0]).pixels;
}

TEST(Baselines, ShadowMapAgreesWithShadowVolumesAwayFromEdges) {
  const auto sv = renderV("hard-sv"), sm = renderV("hard-sm");
  size_t differ = 0, shadowed = 0;
  for (size_t i = 0; i < sv.size(); ++i) {
    ASSERT_TRUE(sm[i] == 0.0f || sm[i] == 1.0f);
    differ += sv[i] != sm[i];
    shadowed += sv[i] == 0.0f;
  }
  EXPECT_GT(shadowed, 300u);
  EXPECT_LT(differ, shadowed / 5) << differ << " of " << shadowed;
}

TEST(Baselines, PcfWithOneTapIsTheHardShadowMap) {
  EXPECT_EQ(renderV("pcf", {{"kernel", "1"}}), renderV("hard-sm"));
  for (float v : renderV("pcf", {{"kernel", "3"}})) {
    const float k = v * 9.0f;
    ASSERT_EQ(k, std::round(k)) << v;  // multiples of 1/9
  }
}

TEST(Baselines, AccumulationStepsAndRgba8Quantization) {
  for (float v : renderV("accum", {{"samples", "16"}})) {
    ASSERT_EQ(v * 16.0f, std::round(v * 16.0f)) << v;
  }
  // RGBA8: each lit sample adds the byte round(255 / 16) = 16; 16 of them
  // saturate at 255, so fully lit reads 1 and k lit samples read 16k / 255.
  size_t full = 0;
  for (float v : renderV("accum", {{"samples", "16"}, {"buffer", "rgba8"}})) {
    const float byte = v * 255.0f;
    ASSERT_EQ(byte, std::round(byte));
    ASSERT_TRUE(static_cast<int>(std::round(byte)) % 16 == 0 || byte == 255.0f) << byte;
    full += byte == 255.0f;
  }
  EXPECT_GT(full, 1000u);
}

TEST(Baselines, AccumulationIsCloserToTheReferenceThanHardShadows) {
  pipeline::ReferenceOptions ro;
  ro.samples = 64;
  const pipeline::Reference ref = pipeline::computeReference(defaultScene(), 0, 96, 96, ro);
  auto rmse = [&](const std::vector<float>& v) {
    return pipeline::compareVisibility(v, ref.visibility, ref.receiver).penumbra.rmse;
  };
  const double accum = rmse(renderV("accum", {{"samples", "64"}}));
  const double sv = rmse(renderV("hard-sv"));
  const double sm = rmse(renderV("hard-sm"));
  const double pcf = rmse(renderV("pcf"));
  EXPECT_LT(accum, 0.5 * sv);
  EXPECT_LT(accum, 0.5 * sm);
  EXPECT_LT(pcf, sm);
}

}  // namespace

namespace {

// Pixels of `v` whose 8-neighbourhood (in `edge`) holds a different value.
bool nearEdge(const std::vector<float>& edge, int w, int h, int x, int y, int radius) {
  const float c = edge[static_cast<size_t>(y) * w + x];
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int xx = std::clamp(x + dx, 0, w - 1), yy = std::clamp(y + dy, 0, h - 1);
      if (edge[static_cast<size_t>(yy) * w + xx] != c) return true;
    }
  return false;
}

TEST(Baselines, HardShadowsAgreeWithTheOneSampleReferenceExceptAtSilhouettes) {
  constexpr int kSize = 128;
  pipeline::ReferenceOptions ro;
  ro.samples = 1;
  ro.jitter = false;  // the light's centre
  const pipeline::Reference ref = pipeline::computeReference(defaultScene(), 0, kSize, kSize, ro);
  for (const auto& [technique, radius, max_share] :
       {std::tuple{"hard-sv", 1, 0.003}, std::tuple{"hard-sm", 2, 0.01}}) {
    const std::vector<float> v = renderV(technique, {}, kSize);
    size_t receivers = 0, differ = 0, away = 0;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        const size_t i = static_cast<size_t>(y) * kSize + x;
        if (!ref.receiver[i]) continue;
        ++receivers;
        if (v[i] == ref.visibility[i]) continue;
        ++differ;
        away += !nearEdge(ref.visibility, kSize, kSize, x, y, radius);
      }
    }
    // Differences only at shadow boundaries (within `radius` pixels of one),
    // and few of those: sample positions and bias, not a different shadow.
    EXPECT_EQ(away, 0u) << technique;
    EXPECT_LT(static_cast<double>(differ) / receivers, max_share)
        << technique << ": " << differ << " of " << receivers;
  }
}

}  // namespace
