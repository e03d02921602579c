// The exact twins (arithmetic=exact): the same algorithm as the emulated
// passes, per pixel in double. Against the emulated path with every
// rounding it can turn off (program=analytic, float32 targets, float
// positions) the twin agrees to 1/255 on all but a handful of pixels (the
// receivers on a caster's own silhouette, whose point falls to either side
// of a quad plane); against the paper's configuration it differs by the
// precision the tables, the packing and the half positions cost.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "tests/pipeline/technique_render.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using Settings = std::map<std::string, std::string>;

pipeline::Scene shipped(const std::string& name) {
  return pipeline::loadScene(testing_support::dataPath("scenes/" + name + ".json"));
}

struct Differences {
  size_t over_1_255 = 0, over_tenth = 0;
};

Differences differences(const std::vector<float>& a, const std::vector<float>& b) {
  Differences d;
  for (size_t i = 0; i < a.size(); ++i) {
    const float e = std::fabs(a[i] - b[i]);
    d.over_1_255 += e > 1.0f / 255.0f;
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
    EXPECT_LE(d.over_1_255, 8u) << name << " " << set.size();
    EXPECT_LE(d.over_tenth, 2u) << name << " " << set.size();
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
  EXPECT_GT(differences(paper, twin).over_1_255, 30u);  // 50 at 96², where the unrounded path has 1
}

TEST(Ssv03Twin, SameBitsForAnyThreadCount) {
  const pipeline::Scene s = shipped("default");
  pipeline::RenderOptions o;
  o.technique = "ssv03";
  o.overrides = {{"arithmetic", "exact"}};
  o.width = o.height = 64;
  o.threads = 1;
  const auto one = pipeline::surfaceValues(*pipeline::render(s, o).visibility[0]).pixels;
  o.threads = 2;
  const auto two = pipeline::surfaceValues(*pipeline::render(s, o).visibility[0]).pixels;
  EXPECT_EQ(one, two);
}

}  // namespace
