// The render driver: hard-sv on the default scene reproduces SCENE.md's
// pass B stencil to the byte (the golden of GoldenHash), V is that stencil's
// complement, its prepass depth is the reference's surface depth, the bytes
// do not depend on the thread count, and parameters
// are validated with the nearest name suggested.
#include <gtest/gtest.h>

#include <filesystem>

#include "pipeline/frame/render.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/mesh/mesh_io.hpp"
#include "pipeline/reference/surface_points.hpp"
#include "pipeline/scene/input_error.hpp"
#include "raster/depth_stencil.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using testing_support::defaultScene;
using testing_support::fnv1a;

std::string errorOf(const pipeline::RenderOptions& o, const pipeline::Scene& s = defaultScene()) {
  try {
    pipeline::render(s, o);
  } catch (const pipeline::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Render, HardSvStencilIsSceneMdPassBAndVIsItsComplement) {
  const std::string dir = testing_support::scratchDir();
  pipeline::RenderOptions o;
  o.technique = "hard-sv";
  o.width = o.height = 256;
  o.threads = 2;
  o.dump_dir = dir;
  // SCENE.md's extrusion (1000 from the light); depth clamp changes nothing
  // here, for nothing of the volume is nearer than the near plane.
  o.overrides = {{"extrusion", "1000"}};
  const pipeline::RenderResult r = pipeline::render(defaultScene(), o);
  ASSERT_EQ(r.passes.size(), 4u);
  EXPECT_EQ(r.passes[0].name, "depth prepass");
  EXPECT_EQ(r.passes[1].name, "shadow volumes (z-pass)");
  EXPECT_EQ(r.passes[2].name, "visibility from stencil");
  EXPECT_EQ(r.passes[3].name, "shading");
  // The dumped stencil after the volumes: the GoldenHash test's stencil.
  const pipeline::Image8 stencil =
      pipeline::readImage8(dir + "/02_shadow_volumes_z_pass_stencil_stencil.png");
  EXPECT_EQ(fnv1a(stencil.pixels.data(), stencil.pixels.size()), 0xf5cacc196612fdb4ull);
  const pipeline::ImageF v = pipeline::surfaceValues(*r.visibility[0]);
  size_t shadowed = 0;
  for (size_t i = 0; i < v.pixels.size(); ++i) {
    EXPECT_EQ(v.pixels[i], stencil.pixels[i] != 0 ? 0.0f : 1.0f);
    shadowed += stencil.pixels[i] != 0;
  }
  EXPECT_GT(shadowed, 1000u);
  EXPECT_GT(r.passes[1].counters.fragments_rasterized, 0u);
  EXPECT_TRUE(std::filesystem::exists(dir + "/04_shading_lit.png"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/03_visibility_from_stencil_v.exr"));
}

// The reference's surface points start where the frame's pixels are: the
// frame's prepass depth (dumped) is surfacePoints()' depth to the bit, for
// the teapots (several objects, one open) at a size that is not a tile multiple.
TEST(Render, PrepassDepthIsTheReferencesSurfaceDepth) {
  const std::string dir = testing_support::scratchDir();
  const pipeline::Scene scene =
      pipeline::loadScene(testing_support::dataPath("scenes/teapots.json"));
  pipeline::RenderOptions o;
  o.technique = "none";
  o.width = 150;
  o.height = 97;
  o.dump_dir = dir;
  pipeline::render(scene, o);
  const pipeline::ImageF depth = pipeline::readImageF(dir + "/01_depth_prepass_depth_depth.exr");
  const pipeline::SurfacePoints sp = pipeline::surfacePoints(scene, 150, 97, 1);
  ASSERT_EQ(depth.pixels.size(), sp.depth_keys.size());
  size_t covered = 0;
  for (size_t i = 0; i < depth.pixels.size(); ++i) {
    ASSERT_EQ(depth.pixels[i],
              raster::depthFromKey(raster::DepthFormat::D24_UNORM_S8_UINT, sp.depth_keys[i]))
        << i;
    covered += sp.object[i] >= 0;
  }
  EXPECT_GT(covered, depth.pixels.size() / 4);
}

TEST(Render, SameBytesForOneAndAllThreads) {
  pipeline::RenderOptions o;
  o.width = o.height = 128;
  o.threads = 1;
  const pipeline::RenderResult a = pipeline::render(defaultScene(), o);
  o.threads = 0;
  const pipeline::RenderResult b = pipeline::render(defaultScene(), o);
  EXPECT_TRUE(std::ranges::equal(a.lit->bytes(), b.lit->bytes()));
  EXPECT_TRUE(std::ranges::equal(a.visibility[0]->bytes(), b.visibility[0]->bytes()));
  for (size_t p = 0; p < a.passes.size(); ++p)
    EXPECT_EQ(a.passes[p].counters, b.passes[p].counters) << a.passes[p].name;
}

TEST(Render, ShadowsOnlyDarken) {
  pipeline::RenderOptions o;
  o.width = o.height = 128;
  o.technique = "none";
  const pipeline::RenderResult lit = pipeline::render(defaultScene(), o);
  for (float v : pipeline::surfaceValues(*lit.visibility[0]).pixels)
    ASSERT_EQ(v, 1.0f);
  o.technique = "hard-sv";
  const pipeline::RenderResult shadowed = pipeline::render(defaultScene(), o);
  size_t darker = 0;
  for (size_t i = 0; i < lit.lit->bytes().size(); ++i) {
    ASSERT_LE(shadowed.lit->bytes()[i], lit.lit->bytes()[i]);
    darker += shadowed.lit->bytes()[i] < lit.lit->bytes()[i];
  }
  EXPECT_GT(darker, 100u);
}

TEST(Render, StatsNameEveryPassCounterAndBuffer) {
  pipeline::RenderOptions o;
  o.width = o.height = 64;
  const pipeline::RenderResult r = pipeline::render(defaultScene(), o);
  const nlohmann::json j = pipeline::renderStats(defaultScene(), r);
  EXPECT_EQ(j["technique"], "hard-sv");
  EXPECT_EQ(j["resolution"], nlohmann::json({64, 64}));
  EXPECT_EQ(j["passes"].size(), 4u);
  EXPECT_EQ(j["passes"][1]["counters"]["fragments_rasterized"],
            r.passes[1].counters.fragments_rasterized);
  EXPECT_EQ(j["buffer_bytes"], 64u * 64u * (5 + 4 + 4));
  EXPECT_EQ(j["parameters"]["mode"], "auto");
  EXPECT_EQ(j["light_emission"], nlohmann::json({"none"}));
  EXPECT_EQ(j["semi_opaque_casters"], "none");
  EXPECT_EQ(j["disk_lights"], nlohmann::json({"not a disk"}));
}

// drawReceivers batches its objects' draws, so the receiver pass counts
// each tile once (a batch's tiles_touched is its tiles' union), as the
// batched prepass of the same objects does: drawn one by one, the tiles
// the bunny and the ground share counted twice. A batch is one submission
// in the log's `draws`, as the prepass's is.
TEST(Render, TheReceiverPassCountsEachTileOnce) {
  pipeline::RenderOptions o;
  o.width = o.height = 256;  // 16 tiles of 64
  o.technique = "hard-sm";
  const pipeline::RenderResult r = pipeline::render(defaultScene(), o);
  const pipeline::PassRecord* prepass = nullptr;
  const pipeline::PassRecord* lookup = nullptr;
  for (const pipeline::PassRecord& p : r.passes) {
    if (p.name == "depth prepass") prepass = &p;
    if (p.name == "shadow lookup") lookup = &p;
  }
  ASSERT_NE(prepass, nullptr);
  ASSERT_NE(lookup, nullptr);
  EXPECT_EQ(lookup->draws, 1);
  EXPECT_EQ(prepass->draws, 1);
  EXPECT_EQ(lookup->counters.tiles_touched, prepass->counters.tiles_touched);
  EXPECT_LE(lookup->counters.tiles_touched, 16u);
  EXPECT_GT(lookup->counters.fragments_shaded, 0u);
}

// stats.json says which scene properties the technique modelled: the
// translucent scene's opacity (summed by dcs08, drawn opaque by hard-sv)
// and the disk scene's disk (sampled by dcs08 and accum, not by ssv03).
TEST(Render, StatsSayWhetherOpacityAndDiskLightsWereModelled) {
  auto stats = [](const std::string& scene, const std::string& technique) {
    const pipeline::Scene s =
        pipeline::loadScene(testing_support::dataPath("scenes/" + scene + ".json"));
    pipeline::RenderOptions o;
    o.technique = technique;
    o.width = o.height = 32;
    return pipeline::renderStats(s, pipeline::render(s, o));
  };
  EXPECT_EQ(stats("translucent", "dcs08")["semi_opaque_casters"], "opacity summed");
  EXPECT_EQ(stats("translucent", "hard-sv")["semi_opaque_casters"], "ignored (drawn opaque)");
  EXPECT_EQ(stats("disk", "dcs08")["disk_lights"], nlohmann::json({"sampled on the disk"}));
  EXPECT_EQ(stats("disk", "accum")["disk_lights"], nlohmann::json({"sampled on the disk"}));
  EXPECT_EQ(stats("disk", "ssv03")["disk_lights"], nlohmann::json({"not sampled on the disk"}));
}

TEST(RenderBadInput, UnknownTechniqueAndParameters) {
  pipeline::RenderOptions o;
  o.technique = "hard-sw";
  EXPECT_EQ(errorOf(o),
            "--technique hard-sw: unknown technique (did you mean 'hard-sv'?); `penumbra list` "
            "shows them");
  o.technique = "hard-sv";
  o.overrides = {{"extrusoin", "5"}};
  EXPECT_EQ(errorOf(o),
            "--set extrusoin: unknown parameter of hard-sv (did you mean 'extrusion'?)");
  o.overrides = {{"extrusion", "far"}};
  EXPECT_EQ(errorOf(o), "--set: extrusion: expected a number, got a string");
  o.overrides = {{"mode", "zfial"}};
  EXPECT_EQ(errorOf(o), "--set: mode: 'zfial' is not one of auto, zpass, zfail");
  pipeline::Scene s = defaultScene();
  s.parameters["hard-sv"] = {{"mod", "zpass"}};
  o.overrides.clear();
  EXPECT_EQ(errorOf(o, s), s.path +
                               ": techniques.hard-sv.mod: unknown parameter of hard-sv (did "
                               "you mean 'mode'?)");
  s.parameters = {{"wedge", nlohmann::json::object()}};
  EXPECT_EQ(errorOf(o, s).find(s.path + ": techniques.wedge: unknown technique"), 0u);
  o.width = 9000;
  o.height = 10;
  EXPECT_EQ(errorOf(o), "--size 9000x10: at most 8192 in each direction");
}

TEST(Techniques, ListedInOrderWithDocumentedParameters) {
  const auto& all = pipeline::techniques();
  ASSERT_GE(all.size(), 2u);
  EXPECT_EQ(all[0]->info().id, "none");
  EXPECT_EQ(all[1]->info().id, "hard-sv");
  for (const auto& t : all)
    for (const pipeline::ParamSpec& p : t->info().params)
      EXPECT_FALSE(p.doc.empty()) << t->info().id << "." << p.name;
}

}  // namespace

namespace {

// A textured quad facing the camera, lit head-on, with a red texture, and a
// rect light whose emission is a two-frame texture sequence.
TEST(Render, MaterialTextureModulatesDiffuseAndEmissionSequencesLoad) {
  const std::string dir = testing_support::scratchDir();
  pipeline::TriangleMesh quad;
  quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  quad.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  quad.triangles = {{0, 1, 2}, {0, 2, 3}};
  pipeline::writeDracoMesh(dir + "/quad.drc", quad);
  pipeline::writePng(dir + "/red.png",
                     pipeline::Image8{2, 2, 3, {255, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0}});
  pipeline::writePng(dir + "/frame0.png", pipeline::Image8{1, 1, 1, {255}});
  pipeline::writePng(dir + "/frame1.png", pipeline::Image8{1, 1, 1, {128}});
  testing_support::writeText(dir + "/s.json", R"({
    "resolution": [32, 32],
    "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
    "ambient": [0, 0, 0],
    "lights": [{"type": "rect", "center": [0, 0, 5], "half_u": [0.5, 0, 0], "half_v": [0, 0.5, 0],
                "emission": ["frame0.png", "frame1.png"]}],
    "objects": [{"mesh": "quad.drc", "material": {"diffuse": [1, 1, 1], "texture": "red.png"}}]
  })");
  const pipeline::Scene s = pipeline::loadScene(dir + "/s.json");
  ASSERT_EQ(s.lights[0].emission.size(), 2u);
  EXPECT_EQ(s.lights[0].emission[1].rgba[0], 128 / 255.0f);
  EXPECT_EQ(s.lights[0].normal(), glm::dvec3(0, 0, 1));
  pipeline::RenderOptions o;
  o.technique = "none";
  const pipeline::RenderResult r = pipeline::render(s, o);
  const uint8_t* centre = r.lit->row(16) + 16 * 4;
  EXPECT_GT(centre[0], 200);  // red survives, lit nearly head-on
  EXPECT_EQ(centre[1], 0);
  EXPECT_EQ(centre[2], 0);
  // The texture's memory is listed.
  EXPECT_EQ(r.buffers.back().name, "texture");
  EXPECT_EQ(r.buffers.back().bytes, 16u);
}

}  // namespace
