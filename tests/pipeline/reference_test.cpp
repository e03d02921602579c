// The Embree reference: reproducible to the bit (a pinned hash, any thread
// count, cached or not), V = 1 where nothing occludes and 0 in the umbra,
// the sample sets on the lights, and the metrics with hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>

#include <glm/geometric.hpp>

#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/input_error.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using testing_support::defaultScene;
using testing_support::fnv1a;

TEST(Reference, SameBitsForAnyThreadCountAndFromTheCache) {
  const std::string dir = testing_support::scratchDir();
  pipeline::ReferenceOptions o;
  o.samples = 16;
  o.threads = 1;
  o.cache_dir = dir;
  const pipeline::Reference a = pipeline::computeReference(defaultScene(), 0, 48, 48, o);
  EXPECT_FALSE(a.from_cache);
  o.threads = 2;
  o.cache_dir.clear();
  const pipeline::Reference b = pipeline::computeReference(defaultScene(), 0, 48, 48, o);
  EXPECT_EQ(0, std::memcmp(a.visibility.data(), b.visibility.data(), a.visibility.size() * 4));
  o.cache_dir = dir;
  const pipeline::Reference c = pipeline::computeReference(defaultScene(), 0, 48, 48, o);
  EXPECT_TRUE(c.from_cache);
  EXPECT_EQ(c.key, a.key);
  EXPECT_EQ(0, std::memcmp(a.visibility.data(), c.visibility.data(), a.visibility.size() * 4));
  EXPECT_EQ(a.receiver, c.receiver);
  // The pinned result: Embree's SSE4.2 kernels, the robust scene flag and the
  // deterministic sample set give these bits on every x86-64 machine.
  EXPECT_EQ(fnv1a(a.visibility.data(), a.visibility.size() * 4), 0x42bcec4ad1cd8da7ull)
      << std::hex << fnv1a(a.visibility.data(), a.visibility.size() * 4);
}

TEST(Reference, LitUmbraAndPenumbraWhereTheyShouldBe) {
  pipeline::ReferenceOptions o;
  o.samples = 64;
  const pipeline::Reference r = pipeline::computeReference(defaultScene(), 0, 64, 64, o);
  size_t lit = 0, umbra = 0, penumbra = 0, background = 0;
  for (size_t i = 0; i < r.visibility.size(); ++i) {
    if (!r.receiver[i]) {
      EXPECT_EQ(r.visibility[i], 1.0f);
      ++background;
      continue;
    }
    const float v = r.visibility[i];
    lit += v == 1.0f;
    umbra += v == 0.0f;
    penumbra += v > 0.0f && v < 1.0f;
  }
  EXPECT_GT(background, 0u);  // the sky above the horizon
  EXPECT_GT(lit, 5 * (umbra + penumbra));
  EXPECT_GT(umbra, 20u);
  EXPECT_GT(penumbra, 20u);
  // Primary rays find (almost) the same surfaces as the depth buffer.
  o.primary_rays = true;
  const pipeline::Reference p = pipeline::computeReference(defaultScene(), 0, 64, 64, o);
  size_t same = 0;
  for (size_t i = 0; i < p.receiver.size(); ++i)
    same += p.receiver[i] == r.receiver[i];
  EXPECT_GT(same, p.receiver.size() * 99 / 100);
}

TEST(LightSamples, StratifiedOnePerCellAndOnTheLight) {
  const auto s = pipeline::stratifiedSamples(16, 3);
  ASSERT_EQ(s.size(), 16u);
  std::set<std::pair<int, int>> cells;
  for (const glm::dvec2& u : s) {
    EXPECT_GE(u.x, 0.0);
    EXPECT_LT(u.x, 1.0);
    cells.insert({static_cast<int>(u.x * 4), static_cast<int>(u.y * 4)});
  }
  EXPECT_EQ(cells.size(), 16u);
  EXPECT_EQ(pipeline::stratifiedSamples(16, 3), s);  // fixed seed, fixed points
  EXPECT_THROW(pipeline::stratifiedSamples(15, 3), pipeline::InputError);

  pipeline::Light sphere;
  sphere.center = {1.5, 3, 1};
  sphere.radius = 0.3;
  const glm::dvec3 p(0.2, 0.0, -0.4);
  for (const glm::dvec2& u : pipeline::stratifiedSamples(64, 5)) {
    const glm::dvec3 q = pipeline::lightSamplePoint(sphere, p, u);
    EXPECT_LE(glm::length(q - sphere.center), 0.3 + 1e-12);
    EXPECT_NEAR(glm::dot(q - sphere.center, glm::normalize(p - sphere.center)), 0.0, 1e-12);
  }
  // Sample (1/2, 1/2) is the centre of the disk and of the rectangle.
  EXPECT_EQ(pipeline::lightSamplePoint(sphere, p, {0.5, 0.5}), sphere.center);
  pipeline::Light rect;
  rect.type = pipeline::LightType::Rect;
  rect.center = {0, 2, 0};
  rect.half_u = {0.5, 0, 0};
  rect.half_v = {0, 0, 0.25};
  EXPECT_EQ(pipeline::lightSamplePoint(rect, p, {0.0, 1.0}), glm::dvec3(-0.5, 2, 0.25));
}

TEST(Metrics, HandComputedValues) {
  const std::vector<float> v = {0.5f, 1.0f, 0.0f, 0.25f, 0.9f};
  const std::vector<float> ref = {0.5f, 0.5f, 0.0f, 1.0f, 0.0f};
  const std::vector<uint8_t> mask = {1, 1, 1, 1, 0};  // the last pixel does not count
  const pipeline::VisibilityMetrics m = pipeline::compareVisibility(v, ref, mask);
  // errors 0, 0.5, 0, -0.75
  EXPECT_EQ(m.receivers.pixels, 4u);
  EXPECT_DOUBLE_EQ(m.receivers.mae, 0.3125);
  EXPECT_DOUBLE_EQ(m.receivers.rmse, std::sqrt(0.203125));
  EXPECT_DOUBLE_EQ(m.receivers.max_abs, 0.75);
  EXPECT_DOUBLE_EQ(m.receivers.p99, 0.75);  // rank ceil(3.96) = 4 of 4
  EXPECT_DOUBLE_EQ(m.receivers.over_1_255, 0.5);
  EXPECT_DOUBLE_EQ(m.receivers.over_1_32, 0.5);
  // penumbra: reference strictly inside (0, 1): pixels 0 and 1.
  EXPECT_EQ(m.penumbra.pixels, 2u);
  EXPECT_DOUBLE_EQ(m.penumbra.mae, 0.25);
  EXPECT_DOUBLE_EQ(m.penumbra.max_abs, 0.5);
  const pipeline::Image8 a{2, 2, 1, {10, 20, 30, 40}}, b{2, 2, 1, {10, 23, 30, 40}};
  EXPECT_NEAR(pipeline::rmse8(a, b), 1.5, 1e-6);  // sqrt(9 / 4); OIIO sums in float
}

}  // namespace
