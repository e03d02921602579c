// The exact twins (arithmetic=exact): the same algorithm as the emulated
// passes, per pixel in double. Against the emulated path with every
// rounding it can turn off (ssv03: program=analytic, float32 targets, float
// positions; wedge02: the float32 LI buffer) the twin agrees to 1/255 on
// all but a handful of pixels (receivers where a float and a double plane
// test disagree: a caster's own silhouette, a wedge's border); against the
// paper's configuration it differs by the precision the paper's formats
// cost.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "pipeline/reference/reference.hpp"
#include "tests/pipeline/technique_render.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using Settings = std::map<std::string, std::string>;

pipeline::Scene shipped(const std::string& name) {
  return pipeline::loadScene(testing_support::dataPath("scenes/" + name + ".json"));
}

struct Differences {
  size_t over_half_step = 0, over_tenth = 0;  // half an 8-bit step: 0.5 / 255
};

Differences differences(const std::vector<float>& a, const std::vector<float>& b) {
  Differences d;
  for (size_t i = 0; i < a.size(); ++i) {
    const float e = std::fabs(a[i] - b[i]);
    d.over_half_step += e > 0.5f / 255.0f;
    d.over_tenth += e > 0.1f;
  }
  return d;
}

Settings with(Settings s, const Settings& more) {
  for (const auto& [k, v] : more)
    s[k] = v;
  return s;
}

TEST(Ssv03Twin, IsTheEmulationWithItsRoundingTurnedOff) {
  const Settings unrounded = {
      {"program", "analytic"}, {"target", "float32"}, {"positions", "float"}};
  const std::vector<std::pair<const char*, Settings>> cases = {
      {"default", {}},
      {"default", {{"overlap", "approximate"}}},
      {"overlap", {}},
      {"overlap", {{"overlap", "approximate"}}},
      {"overlap", {{"split", "2"}}},
      {"textured", {}},
      {"textured", {{"split", "3"}}}};
  for (const auto& [name, set] : cases) {
    const pipeline::Scene s = shipped(name);
    pipeline::RenderResult twin_r;
    const auto twin = testing_support::renderTechniqueV(
        s, "ssv03", with(set, {{"arithmetic", "exact"}}), 96, &twin_r);
    const auto emulated = testing_support::renderTechniqueV(s, "ssv03", with(set, unrounded), 96);
    const Differences d = differences(emulated, twin);
    // 1-16 of 9,216 measured
    EXPECT_LE(d.over_half_step, 24u) << name << " " << set.size() << ": " << d.over_half_step;
    EXPECT_LE(d.over_tenth, 2u) << name << " " << set.size() << ": " << d.over_tenth;
    EXPECT_GT(testing_support::techniqueCounter(twin_r, "twin_pixels"), 5000u);
    EXPECT_GT(testing_support::techniqueCounter(twin_r, "twin_terms"), 1000u);
  }
}

// The paper's configuration (tables, carry-packed RGBA8, half positions)
// against the twin: the precision error is there to see.
TEST(Ssv03Twin, ThePapersConfigurationDiffersByItsPrecision) {
  const pipeline::Scene s = shipped("overlap");
  const auto twin = testing_support::renderTechniqueV(s, "ssv03", {{"arithmetic", "exact"}}, 96);
  const auto paper = testing_support::renderTechniqueV(s, "ssv03", {}, 96);
  EXPECT_GT(differences(paper, twin).over_half_step, 30u)
      << differences(paper, twin).over_half_step;
}

TEST(Wedge02Twin, IsTheFloat32BufferWithoutItsRounding) {
  const std::vector<std::pair<const char*, Settings>> cases = {
      {"default", {}},
      {"cylinder", {}},
      {"overlap", {}},
      {"default", {{"umbra", "hard"}}},
      {"default", {{"falloff", "smooth"}}},
      {"default", {{"skip_shared_sides", "false"}}},
      {"acute", {{"acute_wedges", "2"}}}};
  for (const auto& [name, set] : cases) {
    const pipeline::Scene s = shipped(name);
    pipeline::RenderResult twin_r;
    const auto twin = testing_support::renderTechniqueV(
        s, "wedge02", with(set, {{"arithmetic", "exact"}}), 96, &twin_r);
    const auto f32 =
        testing_support::renderTechniqueV(s, "wedge02", with(set, {{"buffer", "float32"}}), 96);
    const Differences d = differences(f32, twin);
    // 0-30 of 9,216 measured: float32 LI against double, the planes tested in float
    EXPECT_LE(d.over_half_step, 40u) << name << " " << set.size() << ": " << d.over_half_step;
    EXPECT_LE(d.over_tenth, 3u) << name << " " << set.size() << ": " << d.over_tenth;
    EXPECT_GT(testing_support::techniqueCounter(twin_r, "twin_eq3_evaluations"), 100u);
    EXPECT_EQ(testing_support::techniqueCounter(twin_r, "non_finite"), 0u);
  }
}

// Section 5's claim that a shared side plane's values cancel: in double
// they do but for a few rays that meet the plane outside one of the two
// wedges' extents (9 pixels past 1/255 at 96² on the default scene, 3 past
// 0.1); under the R16 buffer's per-fragment rounding evaluating them moves
// 157 pixels, which is what skip_shared_sides saves.
TEST(Wedge02Twin, SharedSidesCancelInDoubleButNotUnderPerFragmentRounding) {
  const pipeline::Scene s = shipped("default");
  auto v = [&](const Settings& set) {
    return testing_support::renderTechniqueV(s, "wedge02", set, 96);
  };
  const Differences exact = differences(
      v({{"arithmetic", "exact"}}), v({{"arithmetic", "exact"}, {"skip_shared_sides", "false"}}));
  const Differences rounded = differences(v({}), v({{"skip_shared_sides", "false"}}));
  EXPECT_LE(exact.over_half_step, 12u) << exact.over_half_step;
  EXPECT_LE(exact.over_tenth, 4u) << exact.over_tenth;
  EXPECT_GT(rounded.over_half_step, 10 * exact.over_half_step) << rounded.over_half_step;
}

// Found, not fixed: thin lit lines cross the bunny's umbra on the ground in
// wedge02's image (pixel (71, 146) at 256²: V 0.945 where the reference
// has 0.199). The twin draws the same lines, so they are the wedges'
// algorithm (their construction), not the buffer's precision: eye rays
// through the gaps that refused joints leave between their own side planes
// (Wedges.RefusedJointsLeaveAGapBetweenTheirOwnSidePlanes). This counts
// them (pixels more than 0.3 brighter than a reference below 0.3) as a
// ratchet until the construction is fixed.
TEST(Wedge02Twin, TheLitStreaksInTheUmbraAreTheAlgorithmsNotThePrecisions) {
  const pipeline::Scene s = shipped("default");
  pipeline::ReferenceOptions ro;
  ro.samples = 256;
  const pipeline::Reference ref = pipeline::computeReference(s, 0, 256, 256, ro);
  auto streaks = [&](const std::vector<float>& v) {
    size_t n = 0;
    for (size_t i = 0; i < v.size(); ++i)
      n += ref.receiver[i] && ref.visibility[i] < 0.3f && v[i] > ref.visibility[i] + 0.3f;
    return n;
  };
  const auto emulated = testing_support::renderTechniqueV(s, "wedge02", {}, 256);
  const auto twin = testing_support::renderTechniqueV(s, "wedge02", {{"arithmetic", "exact"}}, 256);
  EXPECT_GT(emulated[146 * 256 + 71], 0.9f);
  EXPECT_GT(twin[146 * 256 + 71], 0.9f);
  EXPECT_LT(ref.visibility[146 * 256 + 71], 0.3f);
  const size_t e = streaks(emulated), t = streaks(twin);
  EXPECT_GT(t, 0u);
  EXPECT_LE(e, t + 2) << e << " emulated, " << t << " twin";
  EXPECT_LE(e, 50u) << e;  // a ratchet
}

TEST(ExactTwins, SameBitsForAnyThreadCount) {
  for (const char* technique : {"ssv03", "wedge02"}) {
    const pipeline::Scene s = shipped("default");
    pipeline::RenderOptions o;
    o.technique = technique;
    o.overrides = {{"arithmetic", "exact"}};
    o.width = o.height = 64;
    o.threads = 1;
    const auto one = pipeline::surfaceValues(*pipeline::render(s, o).visibility[0]).pixels;
    o.threads = 2;
    const auto two = pipeline::surfaceValues(*pipeline::render(s, o).visibility[0]).pixels;
    EXPECT_EQ(one, two) << technique;
  }
}

}  // namespace
