// Scene files: every shipped scene loads; `default` is SCENE.md's
// bunny_plane to the bit; and every kind of bad input is one InputError
// naming the file and the JSON path, with the nearest key for a typo.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "pipeline/scene/bunny_plane.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/scene.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using testing_support::dataPath;

// A valid scene with one substitution applied to its text.
std::string sceneText(const std::string& from = "", const std::string& to = "") {
  std::string text = R"({
  "name": "t",
  "resolution": [64, 48],
  "camera": {"eye": [0, 1.5, 3.5], "target": [0, 0.4, 0], "up": [0, 1, 0], "fov_y": 45,
             "near": 0.1, "far": 100},
  "lights": [{"type": "sphere", "center": [1.5, 3, 1], "radius": 0.3}],
  "objects": [{"name": "bunny", "mesh": "MESHES/bunny.drc",
               "transform": {"scale": 1, "translate": [0, 0, 0]},
               "material": {"diffuse": [0.9, 0.85, 0.8]}},
              {"name": "ground", "mesh": "MESHES/plane.drc", "casts": false}]
})";
  const std::string meshes = pipeline::meshDirectory();
  for (size_t p; (p = text.find("MESHES")) != std::string::npos;)
    text.replace(p, 6, meshes);
  if (!from.empty()) {
    const size_t p = text.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    text.replace(p, from.size(), to);
  }
  return text;
}

std::string errorOf(const std::string& text) {
  try {
    pipeline::parseScene(text, "s.json", ".");
  } catch (const pipeline::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Scene, EveryShippedSceneLoads) {
  const std::vector<std::string> names = {
      "default", "cylinder", "spheres_plate", "teapots", "landscape", "overlap",  "torus",
      "acute",   "textured", "textured_rgb",  "stacked", "disk",      "animated", "translucent"};
  for (const std::string& n : names) {
    const pipeline::Scene s = pipeline::loadScene(dataPath("scenes/" + n + ".json"));
    EXPECT_EQ(s.name, n);
    EXPECT_FALSE(s.description.empty());
    EXPECT_FALSE(s.lights.empty());
    bool casts = false;
    for (const auto& o : s.objects)
      casts |= o.casts;
    EXPECT_TRUE(casts) << n;
  }
  const pipeline::Scene land = pipeline::loadScene(dataPath("scenes/landscape.json"));
  EXPECT_GE(land.triangleCount(), 100000u);
  const pipeline::Scene overlap = pipeline::loadScene(dataPath("scenes/overlap.json"));
  EXPECT_EQ(overlap.lights[0].type, pipeline::LightType::Rect);
}

TEST(Scene, DefaultIsSceneMdBunnyPlaneToTheBit) {
  const pipeline::Scene s = pipeline::loadScene(dataPath("scenes/default.json"));
  const pipeline::BunnyPlaneScene ref = pipeline::makeBunnyPlane();
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.width, 512);
  EXPECT_EQ(s.height, 512);
  EXPECT_EQ(s.lights[0].center, ref.light_center);
  EXPECT_EQ(s.lights[0].radius, ref.light_radius);
  const auto& bunny = s.objects[0].mesh.positions;
  ASSERT_EQ(bunny.size(), ref.bunny_world.positions.size());
  EXPECT_EQ(0, std::memcmp(bunny.data(), ref.bunny_world.positions.data(),
                           bunny.size() * sizeof(glm::vec3)));
  EXPECT_TRUE(s.objects[0].topology.closed());
  EXPECT_FALSE(s.objects[1].casts);
}

TEST(Scene, TransformsComposeScaleRotateTranslate) {
  const pipeline::Scene s = pipeline::parseScene(
      sceneText(R"("transform": {"scale": 1, "translate": [0, 0, 0]})",
                R"("transform": {"scale": 2, "rotate": {"axis": [0, 1, 0], "degrees": 90},
                                  "translate": [1, 0, 0]})"),
      "s.json", ".");
  const pipeline::Transform& t = s.objects[0].transform;
  // (1, 0, 0) -> scaled (2, 0, 0) -> rotated 90 degrees about +y (0, 0, -2) -> (1, 0, -2).
  const glm::dvec3 p = t.apply({1, 0, 0});
  EXPECT_NEAR(p.x, 1.0, 1e-15);
  EXPECT_EQ(p.y, 0.0);
  EXPECT_EQ(p.z, -2.0);
}

TEST(SceneBadInput, MalformedJsonGivesLineAndColumn) {
  const std::string e = errorOf(sceneText("\"name\": \"t\",", "\"name\": \"t\""));
  EXPECT_NE(e.find("s.json:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed JSON"), std::string::npos) << e;
}

TEST(SceneBadInput, UnknownKeySuggestsTheNearest) {
  const std::string e = errorOf(sceneText("\"radius\": 0.3", "\"radiu\": 0.3, \"radius\": 0.3"));
  EXPECT_EQ(e, "s.json: lights[0].radiu: unknown key 'radiu' (did you mean 'radius'?)");
  EXPECT_EQ(errorOf(sceneText("\"objects\"", "\"objcts\"")),
            "s.json: objcts: unknown key 'objcts' (did you mean 'objects'?)");
}

// A disk light: its frame is Duff et al.'s of the unit normal, scaled by the
// radius, so half_u x half_v points along the normal it was given.
TEST(Scene, ADiskLightHoldsItsFrameScaledByItsRadius) {
  const pipeline::Scene s = pipeline::parseScene(
      sceneText("{\"type\": \"sphere\", \"center\": [1.5, 3, 1], \"radius\": 0.3}",
                "{\"type\": \"disk\", \"center\": [1.5, 3, 1], \"normal\": [0, -2, 0], "
                "\"radius\": 0.5}"),
      "s.json", ".");
  const pipeline::Light& l = s.lights[0];
  EXPECT_EQ(l.type, pipeline::LightType::Disk);
  EXPECT_TRUE(l.isPlanar());
  EXPECT_FALSE(l.isPoint());
  // n = (0, -1, 0): n.z = 0 gives sign = 1 and a = -1, c = 0, so
  // t = (1 + n.x^2 a, c, -n.x) = (1, 0, 0) and b = (c, 1 + n.y^2 a, -n.y) = (0, 0, 1).
  EXPECT_EQ(l.half_u, glm::dvec3(0.5, 0.0, 0.0));
  EXPECT_EQ(l.half_v, glm::dvec3(0.0, 0.0, 0.5));
  EXPECT_EQ(l.normal(), glm::dvec3(0.0, -1.0, 0.0));
  const pipeline::Scene point = pipeline::parseScene(
      sceneText("{\"type\": \"sphere\", \"center\": [1.5, 3, 1], \"radius\": 0.3}",
                "{\"type\": \"disk\", \"center\": [1.5, 3, 1], \"normal\": [0, 1, 0], "
                "\"radius\": 0}"),
      "s.json", ".");
  EXPECT_TRUE(point.lights[0].isPoint());
}

TEST(SceneBadInput, DiskAndRectLightsThatAreNotWhatTheyClaim) {
  const std::string sphere = "{\"type\": \"sphere\", \"center\": [1.5, 3, 1], \"radius\": 0.3}";
  EXPECT_EQ(errorOf(sceneText(sphere,
                              "{\"type\": \"disk\", \"center\": [1.5, 3, 1], "
                              "\"normal\": [0, 0, 0], \"radius\": 0.3}")),
            "s.json: lights[0].normal: the normal has no direction");
  EXPECT_EQ(errorOf(sceneText(sphere,
                              "{\"type\": \"disk\", \"center\": [1.5, 3, 1], "
                              "\"normal\": [0, 1, 0], \"radius\": 0.3, "
                              "\"emission\": \"e.png\"}")),
            "s.json: lights[0].emission: an emission texture needs a rect light with an area (its "
            "texels map to the rectangle)");
  // 0.3 x 0.3 half-edges 0.01 off perpendicular: dot = 0.003.
  EXPECT_EQ(errorOf(sceneText(sphere,
                              "{\"type\": \"rect\", \"center\": [1.5, 3, 1], "
                              "\"half_u\": [0.3, 0, 0], \"half_v\": [0.01, 0, 0.3]}")),
            "s.json: lights[0].half_v: half_u and half_v are not perpendicular (dot 0.003000): a "
            "rect light is a rectangle");
}

TEST(SceneBadInput, WrongTypesAndRanges) {
  EXPECT_EQ(errorOf(sceneText("\"radius\": 0.3", "\"radius\": \"big\"")),
            "s.json: lights[0].radius: expected a number, got a string");
  EXPECT_EQ(errorOf(sceneText("\"radius\": 0.3", "\"radius\": -0.5")),
            "s.json: lights[0].radius: must be in [0.0, 1e+30], got -0.5");
  EXPECT_EQ(errorOf(sceneText("[64, 48]", "[0, 48]")),
            "s.json: resolution[0]: must be an integer in [1, 8192], got 0");
  EXPECT_EQ(errorOf(sceneText("[64, 48]", "[64, 8193]")),
            "s.json: resolution[1]: must be an integer in [1, 8192], got 8193");
  EXPECT_EQ(errorOf(sceneText("[64, 48]", "[64.5, 48]")),
            "s.json: resolution[0]: expected an integer, got 64.5");
  EXPECT_EQ(errorOf(sceneText("\"casts\": false", "\"casts\": 0")),
            "s.json: objects[1].casts: expected true or false, got a number");
  EXPECT_EQ(errorOf(sceneText("\"type\": \"sphere\"", "\"type\": \"tube\"")),
            "s.json: lights[0].type: unknown light type 'tube' (expected 'sphere', 'rect' or "
            "'disk')");
  EXPECT_EQ(errorOf(sceneText("\"near\": 0.1", "\"near\": 200")),
            "s.json: camera.far: must be greater than near");
  EXPECT_EQ(errorOf(sceneText("\"lights\": [", "\"lights\": [], \"x\": [")),
            "s.json: x: unknown key 'x'");
}

TEST(SceneBadInput, MissingKeysAndEmptyLists) {
  EXPECT_EQ(errorOf(sceneText("\"eye\": [0, 1.5, 3.5], ", "")), "s.json: camera.eye: missing");
  EXPECT_EQ(
      errorOf(sceneText(R"("lights": [{"type": "sphere", "center": [1.5, 3, 1], "radius": 0.3}])",
                        R"("lights": [])")),
      "s.json: lights: a scene needs at least one light");
}

TEST(SceneBadInput, NanOrInfinityInATransform) {
  // JSON has no NaN: a literal NaN is malformed JSON, reported with its line.
  const std::string nan =
      errorOf(sceneText("\"translate\": [0, 0, 0]", "\"translate\": [NaN, 0, 0]"));
  EXPECT_NE(nan.find("s.json:8:"), std::string::npos) << nan;
  // 1e999 overflows double: refused by the parser.
  EXPECT_EQ(errorOf(sceneText("\"translate\": [0, 0, 0]", "\"translate\": [1e999, 0, 0]")),
            "s.json: malformed JSON: number overflow parsing '1e999'");
  // Finite numbers whose product overflows float: the mesh after its transform.
  const std::string dir = testing_support::scratchDir();
  testing_support::writeText(dir + "/big.obj", "v 1e30 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
  std::string text = sceneText(pipeline::meshDirectory() + "/bunny.drc", dir + "/big.obj");
  text.replace(text.find("\"scale\": 1"), 10, "\"scale\": 1e9");
  const std::string e = errorOf(text);
  EXPECT_NE(e.find("s.json: objects[0] (" + dir +
                   "/big.obj after its transform): vertex 0 has a "
                   "non-finite coordinate"),
            std::string::npos)
      << e;
}

TEST(SceneBadInput, MissingAndCorruptMeshFiles) {
  const std::string dir = testing_support::scratchDir();
  std::string e =
      errorOf(sceneText(pipeline::meshDirectory() + "/plane.drc", dir + "/nothere.drc"));
  EXPECT_EQ(e, dir + "/nothere.drc: no such mesh file");
  const std::string full = testing_support::readText(pipeline::meshDirectory() + "/bunny.drc");
  testing_support::writeText(dir + "/cut.drc", full.substr(0, 1000));
  e = errorOf(sceneText(pipeline::meshDirectory() + "/bunny.drc", dir + "/cut.drc"));
  EXPECT_EQ(e.rfind(dir + "/cut.drc: ", 0), 0u) << e;
  testing_support::writeText(dir + "/junk.obj", "v 1 2\nf 1 2 3\n");
  e = errorOf(sceneText(pipeline::meshDirectory() + "/bunny.drc", dir + "/junk.obj"));
  EXPECT_EQ(e, dir + "/junk.obj:1: 'v' needs 3 to 4 numbers");
}

TEST(SceneBadInput, MissingSceneFile) {
  try {
    pipeline::loadScene("/nonexistent/scene.json");
    FAIL();
  } catch (const pipeline::InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/scene.json: no such scene file");
  }
}

}  // namespace
