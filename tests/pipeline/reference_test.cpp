// The Embree reference: reproducible to the bit (a pinned hash, any thread
// count, cached or not), V = 1 where nothing occludes and 0 in the umbra,
// the sample sets on the lights, and the metrics with hand-computed values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include <glm/geometric.hpp>

#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/reference/ray_start.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/reference/surface_points.hpp"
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
  EXPECT_EQ(fnv1a(a.visibility.data(), a.visibility.size() * 4), 0xe09271f2cacd2369ull)
      << std::hex << fnv1a(a.visibility.data(), a.visibility.size() * 4);
}

// How many receivers read each V with the light's centre as the one sample.
std::map<float, size_t> centreValues(const pipeline::Scene& s, int size) {
  pipeline::ReferenceOptions o;
  o.samples = 1;
  o.jitter = false;
  o.threads = 2;
  const pipeline::Reference r = pipeline::computeReference(s, 0, size, size, o);
  std::map<float, size_t> values;
  for (size_t i = 0; i < r.visibility.size(); ++i)
    if (r.receiver[i]) ++values[r.visibility[i]];
  return values;
}

// Semi-opaque casters (translucent: opacity 0.5, 0.75, 0.25) seen from the
// light's centre alone: each ray's transmittance is 1 minus the opacities it
// passes, saturated, so every receiver reads a whole quarter, and each of
// the casters' own values appears (0.5 and 0.25 and 0.75 alone, 0 where the
// sphere and the box overlap); the same rays with opacity 1 are hard shadows.
TEST(Reference, SemiOpaqueCastersLetThroughOneMinusTheirSummedOpacity) {
  pipeline::Scene s = pipeline::loadScene(testing_support::dataPath("scenes/translucent.json"));
  std::map<float, size_t> values = centreValues(s, 96);
  for (const auto& [v, n] : values)
    EXPECT_EQ(v * 4.0f, std::round(v * 4.0f)) << v << " on " << n << " pixels";
  for (const float v : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f})
    EXPECT_GT(values[v], 20u) << v << " (" << values.size() << " values)";
  pipeline::ReferenceOptions o;
  o.samples = 1;
  o.jitter = false;
  o.threads = 2;
  const pipeline::Reference r = pipeline::computeReference(s, 0, 96, 96, o);
  for (pipeline::SceneObject& obj : s.objects)
    obj.opacity = 1.0;
  const pipeline::Reference hard = pipeline::computeReference(s, 0, 96, 96, o);
  for (size_t i = 0; i < r.visibility.size(); ++i)
    EXPECT_EQ(hard.visibility[i], r.visibility[i] == 1.0f ? 1.0f : 0.0f) << i;
  EXPECT_NE(hard.key, r.key);
}

// A semi-opaque bunny (opacity 0.25): rays to the light's centre that pass
// through it twice (an ear and the head) see 1 - 2 x 0.25, so 0.5 appears
// beside 0.75, and every V is 1 less a whole number of passes (three: 0.25).
TEST(Reference, ARayThroughASemiOpaqueCasterTwiceCountsItTwice) {
  pipeline::Scene s = defaultScene();
  s.objects[0].opacity = 0.25;
  std::map<float, size_t> values = centreValues(s, 128);
  EXPECT_GT(values[0.75f], 100u);
  EXPECT_GT(values[0.5f], 5u);
  for (const auto& [v, n] : values)
    EXPECT_TRUE(v == 1.0f || v == 0.75f || v == 0.5f || v == 0.25f) << v << " on " << n;
  std::printf("one pass: %zu pixels, two: %zu, three: %zu\n", values[0.75f], values[0.5f],
              values[0.25f]);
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

// A convex caster seen from afar (a D24 step is ~4e-5 along the view ray at
// 8 units) under a small light 3 units away that grazes the terminator: the
// rays of a point that lands under its face used to hit that face (tnear was
// only 1e-4 of the segment). With the ray start of ray_start.hpp no face
// with the whole light above its plane loses a single ray.
TEST(Reference, AConvexCastersLitSideKeepsFullVisibilityAtGrazingLight) {
  const pipeline::Scene scene = pipeline::parseScene(
      R"({"camera": {"eye": [0.0, 0.0, 8.0], "target": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0],
                     "fov_y": 16.0, "near": 0.1, "far": 100.0},
          "lights": [{"type": "sphere", "center": [3.0, 0.0, 0.0], "radius": 0.02}],
          "objects": [{"mesh": ")" +
          testing_support::dataPath("meshes/sphere.drc") + R"(", "transform": {"scale": 1.0}}]})",
      "grazing", "/");
  constexpr int kSize = 160;
  pipeline::ReferenceOptions o;
  o.samples = 16;
  const pipeline::Reference r = pipeline::computeReference(scene, 0, kSize, kSize, o);
  const pipeline::SurfacePoints sp = pipeline::surfacePoints(scene, kSize, kSize);
  const pipeline::Light& light = scene.lights[0];
  const pipeline::TriangleMesh& m = scene.objects[0].mesh;
  size_t lit = 0, grazing = 0, darkened = 0;
  for (size_t i = 0; i < sp.object.size(); ++i) {
    if (sp.object[i] < 0) continue;
    const auto& t = m.triangles[static_cast<size_t>(sp.triangle[i])];
    const glm::dvec3 a(m.positions[t[0]]), b(m.positions[t[1]]), c(m.positions[t[2]]);
    const glm::dvec3 n = glm::normalize(glm::cross(b - a, c - a));
    const double height = glm::dot(n, light.center - a);  // of the light's centre over the plane
    if (height <= 1.01 * light.radius) continue;          // part of the light is below the face
    ++lit;
    // The light's centre less than 3 degrees above the face's plane.
    if (height < std::sin(3.0 * M_PI / 180.0) * glm::length(light.center - a)) ++grazing;
    if (r.visibility[i] != 1.0f) ++darkened;
  }
  EXPECT_EQ(darkened, 0u) << "of " << lit << " lit pixels, " << grazing << " at grazing light";
  EXPECT_GT(lit, 4000u);
  EXPECT_GT(grazing, 300u);
}

// The fast mode traces the same rays in packets on the native ISA: on the
// default scene its V differs from the pinned mode's by at most a few rays
// on a few pixels, far inside the Monte Carlo noise of 64 samples (a
// penumbra pixel's standard deviation is ~0.02 there).
TEST(Reference, FastModeTracesTheSameRaysWithinNoiseOfThePinnedMode) {
  pipeline::ReferenceOptions o;
  o.samples = 64;
  const pipeline::Reference pinned = pipeline::computeReference(defaultScene(), 0, 96, 96, o);
  o.fast = true;
  const pipeline::Reference fast = pipeline::computeReference(defaultScene(), 0, 96, 96, o);
  EXPECT_NE(fast.key, pinned.key);  // cached apart
  size_t differ = 0, penumbra = 0;
  float worst = 0.0f;
  for (size_t i = 0; i < pinned.visibility.size(); ++i) {
    const float d = std::abs(fast.visibility[i] - pinned.visibility[i]);
    differ += d != 0.0f;
    worst = std::max(worst, d);
    penumbra += pinned.visibility[i] > 0.0f && pinned.visibility[i] < 1.0f;
  }
  EXPECT_GT(penumbra, 100u);
  EXPECT_LE(differ, penumbra / 50) << differ << " of " << penumbra;
  EXPECT_LE(worst, 2.0f / 64.0f);
}

// Hand values: the point goes onto the plane, then 2^-18 x its largest
// coordinate magnitude off it toward the sample's side, each component of
// the float origin rounded away from the plane.
TEST(RayStart, ProjectsOntoThePlaneThenOffsetsToTheSideTheRayLeavesBy) {
  const pipeline::RayStart s =
      pipeline::rayStart({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.25, 0.25, -1e-6});
  EXPECT_EQ(s.point, glm::dvec3(0.25, 0.25, 0.0));
  EXPECT_EQ(s.normal, glm::dvec3(0.0, 0.0, 1.0));
  EXPECT_EQ(s.offset, 0x1p-18);  // the largest magnitude is b's and c's 1
  EXPECT_EQ(pipeline::rayOrigin(s, {0.25, 0.25, 5.0}), glm::vec3(0.25f, 0.25f, 0x1p-18f));
  EXPECT_EQ(pipeline::rayOrigin(s, {3.0, 0.0, -5.0}), glm::vec3(0.25f, 0.25f, -0x1p-18f));
  EXPECT_EQ(pipeline::rayOrigin(s, {3.0, 0.0, 0.0}),
            glm::vec3(0.25f, 0.25f, 0x1p-18f));  // in the plane: front

  // x0 (1 +- 2^-18) with x0 = float(1.1) needs 42 bits: the float origin is
  // the first float beyond it, away from the plane, on either side (round
  // to nearest would land on the plane's side of one of them).
  const float x0 = 1.1f;
  const pipeline::RayStart t =
      pipeline::rayStart({x0, 0, 0}, {x0, 1, 0}, {x0, 0, 1}, {1.1, 0.5, 0.5});
  EXPECT_EQ(t.normal, glm::dvec3(1.0, 0.0, 0.0));
  EXPECT_EQ(t.offset, 0x1p-18 * static_cast<double>(x0));
  const double above = static_cast<double>(x0) + t.offset,
               below = static_cast<double>(x0) - t.offset;
  const float up = pipeline::rayOrigin(t, {5.0, 0.5, 0.5}).x;
  EXPECT_GT(static_cast<double>(up), above);
  EXPECT_LT(static_cast<double>(std::nextafter(up, 0.0f)), above);
  const float down = pipeline::rayOrigin(t, {-5.0, 0.5, 0.5}).x;
  EXPECT_LT(static_cast<double>(down), below);
  EXPECT_GT(static_cast<double>(std::nextafter(down, 2.0f)), below);
  EXPECT_TRUE(static_cast<float>(above) != up || static_cast<float>(below) != down);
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
