// The `penumbra` program as a user meets it: exit codes (0, 1, 2), one clear
// line on stderr for bad input, nothing written when the input is bad, the
// files a render writes, and the pixel history printed for --trace-pixel.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "pipeline/frame/build_info.hpp"
#include "pipeline/frame/frame_id.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/reference/metrics.hpp"
#include "tests/pipeline/test_paths.hpp"

#ifndef PENUMBRA_CLI
#error "the build defines PENUMBRA_CLI, the path of the penumbra program"
#endif

namespace {

using testing_support::dataPath;
using testing_support::readText;

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run(const std::string& args, const std::string& dir) {
  // Without CI in the environment: the golden update test sets it itself.
  const std::string cmd = "env -u CI " + std::string(PENUMBRA_CLI) + " " + args + " > " + dir +
                          "/stdout 2> " + dir + "/stderr";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readText(dir + "/stdout"),
          readText(dir + "/stderr")};
}

size_t lines(const std::string& s) {
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

TEST(Cli, HelpOnEverySubcommandExitsZero) {
  const std::string dir = testing_support::scratchDir();
  for (const std::string sub : {"", "render ", "demo ", "list ", "info "}) {
    const CliRun r = run(sub + "--help", dir);
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub << r.out;
  }
}

TEST(Cli, RenderWritesItsFilesAndTracesAPixel) {
  const std::string dir = testing_support::scratchDir();
  const CliRun r = run("render " + dataPath("scenes/default.json") + " --size 96x96 --threads 2 " +
                           "--out " + dir + "/o --trace-pixel 40,60 --set hard-sv.mode=zpass",
                       dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"lit.png", "V.exr", "V_heat.png", "stats.json", "trace.json"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/o/" + f)) << f;
  EXPECT_NE(r.out.find("pixel (40, 60):"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("depth prepass"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shading"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const nlohmann::json trace = nlohmann::json::parse(readText(dir + "/o/trace.json"));
  EXPECT_EQ(trace["pixel"], nlohmann::json({40, 60}));
  EXPECT_GE(trace["fragments"].size(), 2u);
  // Each row says which light its pass computes and which object its draw drew.
  bool light_pass = false, named_shading = false;
  for (const nlohmann::json& f : trace["fragments"]) {
    if (f["pass"] == "shading" || f["pass"] == "depth prepass") {
      EXPECT_TRUE(f["light"].is_null()) << f;
      named_shading |= f["pass"] == "shading" && f["object"].is_string();
    } else {
      EXPECT_EQ(f["light"], 0) << f;
      light_pass = true;
    }
  }
  EXPECT_TRUE(light_pass && named_shading) << trace;
  EXPECT_NE(r.out.find("light  object"), std::string::npos) << r.out;
  // The device's precision model from the command line, recorded in stats.json.
  const CliRun m =
      run("render " + dataPath("scenes/default.json") +
              " --size 32x32 --precision llvmpipe --integer-overflow wrap --out " + dir + "/m",
          dir);
  ASSERT_EQ(m.code, 0) << m.err;
  const nlohmann::json stats = nlohmann::json::parse(readText(dir + "/m/stats.json"));
  EXPECT_EQ(stats["precision_model"],
            "unorm_rounding=gallivm half_rounding=toward_zero_saturate "
            "denormals=flush half_target_denormals=keep unorm8_blend=integer "
            "unorm16_blend=integer integer_overflow=wrap float_blend=gallivm "
            "unorm_decode=times_reciprocal unorm8_filter=fixed_point8 float_filter=fused_lerp "
            "subtexel_bits=8");
  // Which penumbra wrote them: the version and the commit of the build (12
  // hex digits, "-dirty" with uncommitted changes; "unknown" from a tree git
  // cannot read).
  for (const nlohmann::json& j : {stats, trace}) {
    EXPECT_EQ(j["penumbra"]["version"], pipeline::penumbraVersion());
    const std::string commit = j["penumbra"]["commit"];
    // Checked by hand: std::regex trips GCC 12's -Wmaybe-uninitialized under ASan.
    const std::string hash = commit.substr(0, 12);
    const std::string rest = commit.size() > 12 ? commit.substr(12) : "";
    const bool hex =
        hash.size() == 12 && hash.find_first_not_of("0123456789abcdef") == std::string::npos;
    EXPECT_TRUE(commit == "unknown" ||
                (hex && (rest.empty() || rest == "-dirty" || rest == "-unknown-state")))
        << commit;
  }
  const CliRun v = run("--version", dir);
  EXPECT_NE(v.out.find(std::string("penumbra ") + pipeline::penumbraVersion() + " (" +
                       pipeline::penumbraCommit() + ")"),
            std::string::npos)
      << v.out;
}

// --repeat: the frame rendered again in the same process; every frame's and
// every pass's seconds in stats.json, the images and counters the first
// frame's (the same as one render's).
TEST(Cli, RepeatRecordsEveryFramesAndPasssSeconds) {
  const std::string dir = testing_support::scratchDir();
  const std::string args = "render " + dataPath("scenes/default.json") +
                           " --size 64x64 --threads 2 -t wedge02 --out " + dir;
  const CliRun once = run(args + "/once", dir);
  const CliRun r = run(args + "/three --repeat 3", dir);
  ASSERT_EQ(once.code, 0) << once.err;
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 frames: the first "), std::string::npos) << r.out;
  const nlohmann::json a = nlohmann::json::parse(readText(dir + "/once/stats.json"));
  const nlohmann::json b = nlohmann::json::parse(readText(dir + "/three/stats.json"));
  EXPECT_FALSE(a.contains("frame_seconds"));
  ASSERT_EQ(b["frame_seconds"].size(), 3u);
  EXPECT_EQ(b["frame_seconds"][0], b["total_seconds"]);
  ASSERT_EQ(a["passes"].size(), b["passes"].size());
  for (size_t i = 0; i < b["passes"].size(); ++i) {
    const nlohmann::json& p = b["passes"][i];
    ASSERT_EQ(p["seconds_per_frame"].size(), 3u) << p["name"];
    EXPECT_EQ(p["seconds_per_frame"][0], p["seconds"]) << p["name"];
    EXPECT_EQ(p["counters"], a["passes"][i]["counters"]) << p["name"];
  }
  double sum = 0;
  for (const nlohmann::json& p : b["passes"])
    sum += p["seconds_per_frame"][2].get<double>();
  EXPECT_LE(sum, b["frame_seconds"][2].get<double>() * (1 + 1e-9));
  EXPECT_EQ(readText(dir + "/once/lit.png"), readText(dir + "/three/lit.png"));
  EXPECT_EQ(readText(dir + "/once/V.exr"), readText(dir + "/three/V.exr"));
}

// Several lights: each light's passes say which light in stats.json and
// in the dump file names (two lights' "resolve" dumps no longer differ only
// by their number); one light keeps the plain names.
TEST(Cli, EachLightsPassesCarryItsIndex) {
  const std::string dir = testing_support::scratchDir();
  const std::string rgb = dataPath("scenes/textured_rgb.json");
  ASSERT_EQ(run("render " + rgb + " -t hard-sv --size 16x16 -q --out " + dir + "/r --dump-passes " +
                    dir + "/d",
                dir)
                .code,
            0);
  const nlohmann::json stats = nlohmann::json::parse(readText(dir + "/r/stats.json"));
  std::set<int> lights;
  for (const nlohmann::json& p : stats["passes"]) {
    if (p.contains("light")) lights.insert(p["light"].get<int>());
    if (p["name"] == "depth prepass" || p["name"] == "shading") {
      EXPECT_FALSE(p.contains("light"));
    }
  }
  EXPECT_EQ(lights, (std::set<int>{0, 1, 2}));
  int light2 = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/d"))
    light2 += e.path().filename().string().find("_light2_") != std::string::npos;
  EXPECT_GT(light2, 0);
  ASSERT_EQ(run("render " + dataPath("scenes/default.json") + " -t hard-sv --size 16x16 -q --out " +
                    dir + "/r1 --dump-passes " + dir + "/d1",
                dir)
                .code,
            0);
  for (const auto& e : std::filesystem::directory_iterator(dir + "/d1"))
    EXPECT_EQ(e.path().filename().string().find("light"), std::string::npos) << e.path();
}

// A long pass shows while it runs (the ticker redraws it, with its seconds),
// not only once the next pass begins; an unknown total prints no "/0". The
// timings are shortened through the environment so that the test does not
// depend on how long the render takes: any pass longer than the 20 ms tick
// is drawn again while it runs.
TEST(Cli, ProgressShowsTheLongPassWhileItRuns) {
  const std::string dir = testing_support::scratchDir();
  const std::string cmd =
      "PENUMBRA_PROGRESS_AFTER=0 PENUMBRA_PROGRESS_TICK_MS=20 "
      "PENUMBRA_PROGRESS_EVERY_MS=0 " +
      std::string(PENUMBRA_CLI) + " render " + dataPath("scenes/landscape.json") +
      " -t accum --set samples=256 --size 256x256 --threads 1 --out " + dir + "/r > /dev/null 2> " +
      dir + "/err";
  ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 0);
  const std::string err = readText(dir + "/err");
  size_t lines_of_step2 = 0;
  for (size_t p = err.find("render accum: step 2 accumulate 256 hard shadows (");
       p != std::string::npos;
       p = err.find("render accum: step 2 accumulate 256 hard shadows (", p + 1))
    ++lines_of_step2;
  EXPECT_GE(lines_of_step2, 2u) << err;  // at its start, and again while it ran
  EXPECT_NE(err.find("render accum: step 1 depth prepass"), std::string::npos) << err;
  EXPECT_EQ(err.find("/0"), std::string::npos) << err;
}

TEST(Cli, OutputFoldersAreCheckedFirstAndLeftWithoutStaleFiles) {
  const std::string dir = testing_support::scratchDir();
  testing_support::writeText(dir + "/afile", "x");
  for (const std::string& cmd :
       {"render " + dataPath("scenes/default.json") + " --out " + dir + "/afile",
        "reference " + dataPath("scenes/default.json") + " --out " + dir + "/afile",
        "render " + dataPath("scenes/default.json") + " --dump-passes " + dir + "/afile",
        "golden check " + dataPath("golden") + " --report " + dir + "/afile"}) {
    const CliRun r = run(cmd, dir);
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("afile exists and is not a folder"), std::string::npos) << r.err;
  }
  // The default folder ("out", where the command runs) is checked too.
  testing_support::writeText(dir + "/out", "x");
  const std::string in_dir = "cd " + dir + " && env -u CI " + std::string(PENUMBRA_CLI) +
                             " render " + dataPath("scenes/default.json") + " 2> " + dir +
                             "/default_err";
  EXPECT_EQ(WEXITSTATUS(std::system(in_dir.c_str())), 2);
  EXPECT_NE(readText(dir + "/default_err").find("--out out exists and is not a folder"),
            std::string::npos)
      << readText(dir + "/default_err");
  // --junit naming a folder is refused before any case renders.
  const CliRun j = run("golden check " + dataPath("golden") + " --junit " + dir, dir);
  EXPECT_EQ(j.code, 2);
  EXPECT_NE(j.err.find("is a folder, not a file"), std::string::npos) << j.err;
  EXPECT_TRUE(j.out.empty()) << j.out;
  const std::string out = " --size 16x16 -q --out " + dir + "/r";
  ASSERT_EQ(
      run("render " + dataPath("scenes/textured_rgb.json") + out + " --trace-pixel 3,3", dir).code,
      0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/r/V2.exr"));
  ASSERT_EQ(run("render " + dataPath("scenes/default.json") + out, dir).code, 0);
  for (const char* gone : {"V1.exr", "V2.exr", "V1_heat.png", "trace.json"})
    EXPECT_FALSE(std::filesystem::exists(dir + "/r/" + gone)) << gone;
  EXPECT_TRUE(std::filesystem::exists(dir + "/r/V.exr"));
}

TEST(Cli, ListAndInfo) {
  const std::string dir = testing_support::scratchDir();
  CliRun r = run("list", dir);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("hard-sv"), std::string::npos);
  EXPECT_NE(r.out.find("extrusion (number"), std::string::npos);
  r = run("info " + dataPath("scenes/teapots.json"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("open; 64 boundary"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("total: 5250 triangles"), std::string::npos) << r.out;
  r = run("info " + dataPath("scenes/animated.json") + " --frame 2", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("emission: 4 texture(s), frame 2 in use"), std::string::npos) << r.out;
}

// Each bad input: exit 2, one line on stderr containing `expect`, no output folder.
void expectBadInput(const std::string& args, const std::string& expect) {
  static int n = 0;
  const std::string dir = testing_support::scratchDir(false) + "/bad" + std::to_string(n++);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const CliRun r = run(args + " --out " + dir + "/o", dir);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
  EXPECT_EQ(lines(r.err), 1u) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/o")) << args;
}

TEST(CliBadInput, EveryBadInputIsExitTwoOneLineNothingWritten) {
  const std::string dir = testing_support::scratchDir() + "/scenes";
  std::filesystem::create_directories(dir);
  const std::string scene = dataPath("scenes/default.json");
  // Scenes written to files: malformed, unknown key, wrong type, negative radius.
  const std::string good = readText(scene);
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t p = text.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    text.replace(p, from.size(), to);
    const std::string path = dir + "/" + name + ".json";
    testing_support::writeText(path, text);
    return path;
  };
  // Mesh paths are relative to the scene file: ../meshes beside the scenes folder.
  std::filesystem::create_directories(dir + "/../meshes");
  for (const char* m : {"bunny.drc", "plane.drc"}) {
    std::filesystem::copy_file(dataPath(std::string("meshes/") + m), dir + "/../meshes/" + m,
                               std::filesystem::copy_options::overwrite_existing);
  }
  expectBadInput(
      "render " + variant("malformed", "\"name\": \"default\",", "\"name\": \"default\""),
      "malformed.json:");
  expectBadInput("render " + variant("typo", "\"radius\": 0.3", "\"radus\": 0.3"),
                 "lights[0].radus: unknown key 'radus' (did you mean 'radius'?)");
  expectBadInput("render " + variant("type", "\"radius\": 0.3", "\"radius\": [0.3]"),
                 "lights[0].radius: expected a number, got an array");
  expectBadInput("render " + variant("negative", "\"radius\": 0.3", "\"radius\": -0.3"),
                 "lights[0].radius: must be in [0.0, 1e+30], got -0.3");
  expectBadInput("render " + variant("zero", "[512, 512]", "[0, 512]"),
                 "resolution[0]: must be an integer in [1, 8192], got 0");
  expectBadInput("render " + variant("nomesh", "../meshes/bunny.drc", "../meshes/gone.drc"),
                 "gone.drc: no such mesh file");
  testing_support::writeText(dir + "/../meshes/cut.drc",
                             readText(dataPath("meshes/bunny.drc")).substr(0, 500));
  expectBadInput("render " + variant("cut", "../meshes/bunny.drc", "../meshes/cut.drc"),
                 "cut.drc: ");
  testing_support::writeText(dir + "/../meshes/junk.obj", "v 1 2 x\nf 9 9 9\n");
  expectBadInput("render " + variant("junk", "../meshes/bunny.drc", "../meshes/junk.obj"),
                 "junk.obj:1: 'x' is not a number");
  expectBadInput(
      "render " + variant("nan", "\"receives\": true",
                          "\"receives\": true, \"transform\": {\"translate\": [NaN, 0, 0]}"),
      "nan.json:");
  // Command-line mistakes.
  expectBadInput("render " + scene + " --size 0x10", "--size 0x10: each side must be in [1, 8192]");
  expectBadInput("render " + scene + " --size 9000x9000", "--size 9000x9000: each side must be in");
  expectBadInput("render " + scene + " --size big", "--size big: expected WIDTHxHEIGHT");
  expectBadInput("render " + scene + " --technique wedge", "--technique wedge: unknown technique");
  expectBadInput("render " + scene + " --set extrusoin=3", "did you mean 'extrusion'?");
  expectBadInput("render " + scene + " --trace-pixel 600,3",
                 "--trace-pixel 600,3: outside the 512x512 image");
  expectBadInput("render " + scene + " --repeat 0", "--repeat: Value 0 not in range 1 to 1000");
  expectBadInput("render " + scene + " --precision gpu",
                 "--precision gpu: expected reference, d3d11 or llvmpipe");
  expectBadInput("render " + scene + " --integer-overflow clamp",
                 "--integer-overflow clamp: expected saturate or wrap");
  expectBadInput("render " + scene + " --technique ssv03 --set split=2",
                 "ssv03: split needs a rect light (light 0 is a sphere)");
  expectBadInput("render " + scene + " --technique ssv03 --set carry_bits=1",
                 "ssv03: channels x (8 - carry_bits) must be at most 24 bits");
  expectBadInput("render " + scene + " --technique wedge02 --set buffer=r8",
                 "wedge02: buffer=r8 holds [-128, 127], so k must be at most 127 (got 255)");
  expectBadInput("render " + scene + " --technique dcs08 --set base=256 --set samples=128",
                 "dcs08: base 256 holds 12 counters a target, so 128 counters in 4 RGBA32F "
                 "targets do not fit (11 targets needed)");
  expectBadInput("render " + scene + " --technique dcs08 --set samples=128 --set targets=2",
                 "dcs08: no base fits 128 counters in 2 RGBA32F targets (base 8 holds 32 "
                 "counters a target)");
  expectBadInput("render " + scene + " --technique dcs08 --set base=32", "'32' is not one of");
  expectBadInput(
      "render " + scene + " --technique dcs08 --set lighting=per_sample --set interleave=true",
      "dcs08: lighting=per_sample with interleave=true: the interleave filter recombines V, not "
      "per-sample light");
  expectBadInput("render " + scene + " --technique dcs08 --set opacity_levels=0", "opacity_levels");
  expectBadInput("render " + scene + " --technique flood04 --set passes=0",
                 "passes: must be an integer in [1, 4096], got 0");
  expectBadInput("render " + scene + " --technique flood04 --set table_size=3",
                 "table_size: must be an integer in [4, 2048], got 3");
  expectBadInput("render " + scene + " --size 64x64 --technique flood04 --set margin=4090",
                 "flood04 margin 4090: the enlarged image 8244x8244 is larger than 8192 on a side");
  expectBadInput("render " + scene + " --technique ssoc07 --set chain=0",
                 "chain: must be an integer in [1, 7], got 0");
  expectBadInput("render " + scene + " --technique ssoc07 --set bias=-0.1",
                 "bias: must be in [0.0, 10.0], got -0.1");
  expectBadInput("render " + scene + " --technique ssoc07 --set map_size=8",
                 "map_size: must be an integer in [16, 4096], got 8");
  expectBadInput("render " + scene + " --technique ssoc07 --set maps=three",
                 "'three' is not one of");
  expectBadInput("reference " + scene + " --light 1 --size 8x8",
                 "--light 1: the scene has 1 light(s), 0 to 0");
  expectBadInput("render " + variant("sphere_emission", "\"radius\": 0.3",
                                     "\"radius\": 0.3, \"emission\": \"../meshes/plane.drc\""),
                 "lights[0].emission: ");
  const std::string animated = dataPath("scenes/animated.json");
  expectBadInput("render " + animated + " --frame 4",
                 "frame 4 (--frame): lights[0]: the emission sequence has 4 frames (0-3)");
  expectBadInput("render " + animated + " --frame -1", "--frame");
  expectBadInput("reference " + animated + " --frame 7 --size 8x8", "sequence has 4 frames");
  expectBadInput("render /no/such.json", "/no/such.json: no such scene file");
  expectBadInput("render", "scene is required");
  expectBadInput("render " + scene + " --frobnicate", "frobnicate");
  expectBadInput("render " + scene + " --threads -1", "--threads");
  expectBadInput("bogus", "subcommand");
}

}  // namespace

namespace {

// data/golden, scenes and meshes under dir (the manifest's scene paths are relative).
void copyGoldensWithTheirScenes(const std::string& dir) {
  for (const char* sub : {"golden", "scenes", "meshes"}) {
    std::filesystem::copy(dataPath(sub), dir + "/" + sub, std::filesystem::copy_options::recursive);
  }
}

TEST(CliGolden, CheckPassesOnTheShippedGoldensAndFailsOnACorruptedOne) {
  const std::string dir = testing_support::scratchDir();
  copyGoldensWithTheirScenes(dir);
  CliRun r =
      run("golden check " + dir + "/golden --only default.hard-sv --report " + dir + "/rep", dir);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ok       default.hard-sv"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 of "), std::string::npos) << r.out;  // says how many it checked
  // A typo in --only is an error naming the nearest case, not a pass that checked nothing.
  const CliRun typo = run("golden check " + dir + "/golden --only default.hard_sv", dir);
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.err.find("golden check: no case default.hard_sv in"), std::string::npos)
      << typo.err;
  EXPECT_NE(typo.err.find("(did you mean default.hard-sv?)"), std::string::npos) << typo.err;
  // Replace the golden's lit image by another case's: a mismatch, exit 1.
  std::filesystem::copy_file(dir + "/golden/default.none/lit.png",
                             dir + "/golden/default.hard-sv/lit.png",
                             std::filesystem::copy_options::overwrite_existing);
  std::string json = readText(dir + "/golden/default.hard-sv.json");
  const std::string none = readText(dir + "/golden/default.none.json");
  const auto hashOf = [](const std::string& j) {
    const size_t p = j.find("\"hash\": \"");
    return j.substr(p + 9, 16);
  };
  json.replace(json.find(hashOf(json)), 16, hashOf(none));
  testing_support::writeText(dir + "/golden/default.hard-sv.json", json);
  r = run("golden check " + dir + "/golden --only default.hard-sv --report " + dir + "/rep", dir);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("default.hard-sv/lit: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pixels differ; first at ("), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/rep/default.hard-sv/lit.heat.png"));
  EXPECT_NE(r.out.find("1 not matching"), std::string::npos) << r.out;
  // The golden restored: the case passes, and its report images of the
  // failing run are gone (a report folder shows only this run's failures).
  std::filesystem::copy(
      dataPath("golden/default.hard-sv"), dir + "/golden/default.hard-sv",
      std::filesystem::copy_options::overwrite_existing | std::filesystem::copy_options::recursive);
  std::filesystem::copy_file(dataPath("golden/default.hard-sv.json"),
                             dir + "/golden/default.hard-sv.json",
                             std::filesystem::copy_options::overwrite_existing);
  r = run("golden check " + dir + "/golden --only default.hard-sv --report " + dir + "/rep", dir);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/rep/default.hard-sv"));
}

// A manifest of golden cases on `default` at 16 x 16 in DIR/g: each case
// {name, technique, extra JSON members (", \"set\": {...}")}.
struct ManifestCase {
  std::string name, technique, extra;
};
void writeManifest(const std::string& dir, const std::vector<ManifestCase>& cases) {
  std::string text = "{\"cases\": [\n";
  for (size_t i = 0; i < cases.size(); ++i) {
    text += "  {\"name\": \"" + cases[i].name + "\", \"scene\": \"" +
            dataPath("scenes/default.json") + "\", \"technique\": \"" + cases[i].technique +
            "\", \"size\": [16, 16]" + cases[i].extra + "}" + (i + 1 < cases.size() ? ",\n" : "\n");
  }
  std::filesystem::create_directories(dir + "/g");
  testing_support::writeText(dir + "/g/manifest.json", text + "]}");
}

// list and info for a machine: JSON with the version, every technique's
// parameters with their types, ranges and defaults, and a scene's lights
// and objects with what the shadow-volume techniques need to know.
TEST(Cli, ListAndInfoPrintJson) {
  const std::string dir = testing_support::scratchDir();
  CliRun r = run("list --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json list = nlohmann::json::parse(r.out);
  EXPECT_TRUE(list["penumbra"].contains("commit"));
  ASSERT_EQ(list["techniques"].size(), pipeline::techniques().size());
  const nlohmann::json& dcs = list["techniques"].back();
  EXPECT_EQ(dcs["id"], "dcs08");
  EXPECT_EQ(dcs["sums_opacity"], true);
  EXPECT_EQ(dcs["parameters"][0]["name"], "samples");
  EXPECT_EQ(dcs["parameters"][0]["type"], "int");
  EXPECT_EQ(dcs["parameters"][0]["range"], nlohmann::json({1.0, 128.0}));
  EXPECT_EQ(dcs["parameters"][0]["default"], 64);
  EXPECT_EQ(dcs["parameters"][1]["choices"], nlohmann::json({"auto", "256", "64", "16", "8"}));
  r = run("info " + dataPath("scenes/disk.json") + " --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json info = nlohmann::json::parse(r.out);
  EXPECT_EQ(info["name"], "disk");
  EXPECT_EQ(info["lights"][0]["type"], "disk");
  EXPECT_EQ(info["lights"][0]["radius"], 0.4);
  const nlohmann::json n = info["lights"][0]["normal"];
  const double len =
      std::sqrt(n[0].get<double>() * n[0].get<double>() + n[1].get<double>() * n[1].get<double>() +
                n[2].get<double>() * n[2].get<double>());
  EXPECT_NEAR(len, 1.0, 1e-12);
  EXPECT_EQ(info["objects"][0]["name"], "bunny");
  EXPECT_EQ(info["objects"][0]["closed"], true);
  EXPECT_EQ(info["objects"][1]["boundary_edges"], 4);
  EXPECT_EQ(info["triangles"], info["objects"][0]["triangles"].get<size_t>() +
                                   info["objects"][1]["triangles"].get<size_t>());
  r = run("info " + dataPath("scenes/translucent.json") + " --json", dir);
  EXPECT_EQ(nlohmann::json::parse(r.out)["objects"][1]["opacity"], 0.75);
}

// golden check --shard i/n over n machines: the shards are disjoint and
// together the whole run, case for case (names, statuses, messages, in
// manifest order, byte for byte once the timings are set aside); merge
// joins their JSON reports into the whole run's summary, JSON and JUnit,
// refuses a shard given twice, and fails a run missing a shard.
TEST(CliGolden, ShardsMergeIntoTheWholeCheck) {
  const std::string dir = testing_support::scratchDir();
  std::vector<ManifestCase> cases;
  for (const char* t : {"none", "hard-sv", "hard-sm", "pcf", "accum"})
    cases.push_back({std::string("a.") + t, t, ""});
  writeManifest(dir, cases);
  ASSERT_EQ(run("golden update " + dir +
                    "/g --only a.none --only a.hard-sv --only a.pcf "
                    "--only a.accum",
                dir)
                .code,
            0);  // a.hard-sm has no golden: a failure the merge must keep
  auto withoutTimes = [](nlohmann::json j) {
    for (nlohmann::json& c : j["cases"])
      c.erase("seconds");
    j.erase("shard");
    return j;
  };
  CliRun whole = run("golden check " + dir + "/g --json", dir);
  EXPECT_EQ(whole.code, 1);
  std::vector<std::string> files;
  size_t checked = 0;
  for (int i = 0; i < 3; ++i) {
    const std::string f = dir + "/shard" + std::to_string(i) + ".json";
    const CliRun r =
        run("golden check " + dir + "/g --json --shard " + std::to_string(i) + "/3", dir);
    testing_support::writeText(f, r.out);
    checked += nlohmann::json::parse(r.out)["checked"].get<size_t>();
    files.push_back(f);
  }
  EXPECT_EQ(checked, 5u);  // disjoint: every case once
  CliRun merged = run("golden merge " + files[2] + " " + files[0] + " " + files[1] +
                          " --json --junit " + dir + "/all.xml",
                      dir);
  EXPECT_EQ(merged.code, 1);
  EXPECT_EQ(withoutTimes(nlohmann::json::parse(merged.out)),
            withoutTimes(nlohmann::json::parse(whole.out)));
  const std::string xml = readText(dir + "/all.xml");
  EXPECT_NE(xml.find(R"(tests="5" failures="1" errors="0")"), std::string::npos) << xml;
  merged = run("golden merge " + files[0] + " " + files[1] + " " + files[2], dir);
  EXPECT_NE(merged.out.find("5 golden cases, 1 not matching"), std::string::npos) << merged.out;
  CliRun twice = run("golden merge " + files[0] + " " + files[1] + " " + files[0], dir);
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.err.find(files[0] + ": shard 0/3 given twice (also " + files[0] + ")"),
            std::string::npos)
      << twice.err;
  CliRun missing = run("golden merge " + files[0] + " " + files[2], dir);
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.out.find("FAILED   shard 1/3: no report, its cases were not checked"),
            std::string::npos)
      << missing.out;
  EXPECT_EQ(run("golden check " + dir + "/g --shard 3/3", dir).code, 2);
}

// A golden no case names any more (a case renamed or removed) is reported
// by check as stale, in its lines and its JSON, without failing the run;
// prune removes exactly the stale goldens, and is refused in CI. A case may
// name the precision preset it renders with, which its golden records.
TEST(CliGolden, StaleGoldensAreReportedAndPrunedAndACaseNamesItsPrecision) {
  const std::string dir = testing_support::scratchDir();
  writeManifest(
      dir, {{"a.none", "none", ""}, {"b.llvmpipe", "hard-sv", ", \"precision\": \"llvmpipe\""}});
  CliRun r = run("golden update " + dir + "/g --all", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(readText(dir + "/g/b.llvmpipe.json").find("\"model\": \"llvmpipe"), std::string::npos)
      << readText(dir + "/g/b.llvmpipe.json");
  std::filesystem::copy(dir + "/g/a.none", dir + "/g/z.old");
  std::filesystem::copy(dir + "/g/a.none.json", dir + "/g/z.old.json");
  std::filesystem::create_directories(dir + "/g/notes");  // no notes.json: not a golden
  r = run("golden check " + dir + "/g", dir);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("stale    z.old: no case in " + dir + "/g/manifest.json names it"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("2 golden cases, 0 not matching, 1 stale"), std::string::npos) << r.out;
  r = run("golden check " + dir + "/g --json", dir);
  EXPECT_EQ(nlohmann::json::parse(r.out)["stale"], nlohmann::json({"z.old"}));
  const std::string ci = "CI=true " + std::string(PENUMBRA_CLI) + " golden prune " + dir +
                         "/g > /dev/null 2> " + dir + "/prune_err";
  const int status = std::system(ci.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
  EXPECT_NE(readText(dir + "/prune_err").find("refusing to remove goldens in CI"),
            std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir + "/g/z.old.json"));
  r = run("golden prune " + dir + "/g", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("removed  z.old"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/g/z.old.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/g/z.old"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/g/a.none.json"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/g/notes"));
  r = run("golden check " + dir + "/g", dir);
  EXPECT_NE(r.out.find("2 golden cases, 0 not matching\n"), std::string::npos) << r.out;
  writeManifest(dir, {{"a.none", "none", ", \"precision\": \"gl2\""}});
  r = run("golden check " + dir + "/g", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cases[0].precision: 'gl2' is not reference, d3d11 or llvmpipe"),
            std::string::npos)
      << r.err;
}

// A manifest with a case that cannot render (a parameter its technique
// lacks; a split light on a sphere) between good ones: check runs every
// case, names the bad ones and says why, summarises, exits 1; update
// renders every case first and writes nothing, naming the case.
TEST(CliGolden, ACaseThatCannotRenderIsReportedByNameAndUpdateWritesNothing) {
  const std::string dir = testing_support::scratchDir();
  const std::string scene = dataPath("scenes/default.json");
  std::filesystem::create_directories(dir + "/g");
  testing_support::writeText(
      dir + "/g/manifest.json",
      R"({"cases": [
    {"name": "a.none", "scene": ")" +
          scene + R"(", "technique": "none", "size": [16, 16]},
    {"name": "b.typo", "scene": ")" +
          scene + R"(", "technique": "wedge02", "size": [16, 16], "set": {"kk": 127}},
    {"name": "c.split", "scene": ")" +
          scene + R"(", "technique": "ssv03", "size": [16, 16], "set": {"split": 2}},
    {"name": "d.hard-sv", "scene": ")" +
          scene + R"(", "technique": "hard-sv", "size": [16, 16]}]})");
  CliRun r = run("golden update " + dir + "/g --all", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("golden update: case b.typo cannot render (nothing written): golden case "
                       "b.typo: set kk: unknown parameter of wedge02 (did you mean 'k'?)"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/g/a.none.json"));  // the case before: not written
  r = run("golden update " + dir + "/g --only a.none --only d.hard-sv", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("golden check " + dir + "/g", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("ok       a.none"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAILED   b.typo: cannot render: golden case b.typo: set kk: unknown"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("FAILED   c.split: cannot render: ssv03: split needs a rect light"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("ok       d.hard-sv"), std::string::npos) << r.out;  // after the bad ones
  EXPECT_NE(r.out.find("4 golden cases, 0 not matching, 2 could not render"), std::string::npos)
      << r.out;
  // The same report for machines: JSON on stdout, JUnit XML in a file.
  r = run("golden check " + dir + "/g --json --junit " + dir + "/junit.xml", dir);
  EXPECT_EQ(r.code, 1);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["cases"].size(), 4u);
  EXPECT_EQ(j["errors"], 2);
  EXPECT_EQ(j["failures"], 0);
  EXPECT_EQ(j["cases"][0]["status"], "ok");
  EXPECT_EQ(j["cases"][1]["status"], "cannot-render");
  const std::string xml = readText(dir + "/junit.xml");
  EXPECT_NE(xml.find(R"(tests="4" failures="0" errors="2")"), std::string::npos) << xml;
  EXPECT_NE(xml.find(R"(<testcase classname="golden" name="d.hard-sv")"), std::string::npos);
  EXPECT_NE(xml.find("<error type=\"cannot-render\" message=\"cannot render: golden case b.typo: "
                     "set kk: unknown parameter of wedge02 (did you mean &apos;k&apos;?)\""),
            std::string::npos)
      << xml;
  std::filesystem::remove(dir + "/g/d.hard-sv/lit.png");  // a corrupt golden is a failure
  r = run("golden check " + dir + "/g --only d.hard-sv --junit " + dir + "/junit.xml", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(readText(dir + "/junit.xml").find(R"(tests="1" failures="1" errors="0")"),
            std::string::npos);
}

TEST(CliGolden, UpdateRewritesOnlyWhatIsNamedAndNotInCi) {
  const std::string dir = testing_support::scratchDir();
  copyGoldensWithTheirScenes(dir);
  CliRun r = run("golden update " + dir + "/golden", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("name the cases to rewrite with --only NAME, or --all"), std::string::npos);
  r = run("golden update " + dir + "/golden --only default.hard_sv", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no case default.hard_sv in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(did you mean default.hard-sv?)"), std::string::npos) << r.err;
  r = run("golden update " + dir + "/golden --only default.none", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("unchanged default.none"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("default.hard-sv"), std::string::npos) << r.out;
  std::filesystem::remove_all(dir + "/golden/torus.none");
  std::filesystem::remove(dir + "/golden/torus.none.json");
  r = run("golden check " + dir + "/golden --only torus.none", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("torus.none: no golden"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/golden/torus.none.json"));  // not created
  r = run("golden update " + dir + "/golden --only torus.none", dir);
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("torus.none/lit: new -> "), std::string::npos) << r.out;
  const std::string cmd = "CI=true " + std::string(PENUMBRA_CLI) + " golden update " + dir +
                          "/golden --all > /dev/null 2> " + dir + "/err";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 2);
  EXPECT_NE(readText(dir + "/err").find("refusing to rewrite goldens in CI (CI=true); use --force"),
            std::string::npos);
}

}  // namespace

namespace {

TEST(CliBench, ShardsMergeIntoTheWholeSweep) {
  const std::string dir = testing_support::scratchDir();
  for (const char* shard : {"0/2", "1/2"}) {
    const std::string out = dir + "/s" + std::string(shard).substr(0, 1);
    const CliRun r = run(
        std::string("bench --quick --quiet --cache \"\" --shard ") + shard + " --out " + out, dir);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const CliRun m = run(
      "bench --merge " + dir + "/s0/results.json " + dir + "/s1/results.json --out " + dir + "/all",
      dir);
  ASSERT_EQ(m.code, 0) << m.err;
  const nlohmann::json all = nlohmann::json::parse(readText(dir + "/all/results.json"));
  ASSERT_EQ(all["results"].size(), 10u);  // every configuration of --quick once
  const std::string csv = readText(dir + "/all/results.csv");
  EXPECT_EQ(csv.rfind("scene,width,height,configuration,median_ms,ratio_to_reference", 0), 0u);
  EXPECT_EQ(lines(csv), 11u);
  EXPECT_NE(m.out.find("| default | 128x128 | reference samples=64 |"), std::string::npos) << m.out;
  // A shard twice, or one missing, is refused with one line and nothing written.
  const CliRun twice = run("bench --merge " + dir + "/s0/results.json " + dir +
                               "/s0/results.json --out " + dir + "/twice",
                           dir);
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.err.find("shard 0/2 is already in"), std::string::npos) << twice.err;
  const CliRun missing =
      run("bench --merge " + dir + "/s1/results.json --out " + dir + "/missing", dir);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("shard 0/2 is missing"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/twice") ||
               std::filesystem::exists(dir + "/missing"));
  const CliRun bad = run("bench --quick --shard 2/2", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--shard 2/2: expected i/n with 0 <= i < n"), std::string::npos);
}

}  // namespace

namespace {

// Every light is judged: the RGB emission scene's three lights pool their
// pixels (three times the receivers of one), and a paper technique's error
// comes split against its exact twin.
TEST(CliBench, JudgesEveryLightAndSplitsThePaperTechniquesError) {
  const std::string dir = testing_support::scratchDir();
  testing_support::writeText(
      dir + "/sweep.json",
      R"({"scenes": [")" + testing_support::dataPath("scenes/textured_rgb.json") +
          R"("], "sizes": [[32, 32]], "runs": 1, "warmup": 0, "reference_samples": 16,
           "configs": [{"technique": "ssv03"}, {"technique": "hard-sv"}]})");
  const CliRun r =
      run("bench " + dir + "/sweep.json --quiet --cache \"\" --out " + dir + "/b", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json res = nlohmann::json::parse(readText(dir + "/b/results.json"))["results"];
  ASSERT_EQ(res.size(), 2u);
  EXPECT_EQ(res[0]["lights"], 3);
  EXPECT_EQ(res[0]["reference"]["keys"].size(), 3u);
  EXPECT_EQ(res[0]["metrics"]["receivers"]["pixels"].get<size_t>() % 3, 0u);
  EXPECT_GT(res[0]["metrics"]["receivers"]["pixels"].get<size_t>(), 3u * 32u * 20u);
  EXPECT_TRUE(res[0].contains("precision") && res[0].contains("algorithm"));
  EXPECT_FALSE(res[1].contains("precision"));  // hard-sv has no twin
  EXPECT_NE(readText(dir + "/b/bench.md").find("textured_rgb 3 lights"), std::string::npos);
}

// A sweep's scene entry may set the light's radius (a light-radius series):
// the rows carry the scene's name with the radius, the reference is the
// smaller light's (a point light's V has no penumbra pixels), and a rect
// light, which has no radius, is refused with one line.
TEST(CliBench, ASceneEntrySetsTheLightRadius) {
  const std::string dir = testing_support::scratchDir();
  const std::string scene = testing_support::dataPath("scenes/default.json");
  testing_support::writeText(
      dir + "/sweep.json",
      R"({"scenes": [{"path": ")" + scene + R"(", "light_radius": 0.0}, ")" + scene +
          R"("], "sizes": [[24, 24]], "runs": 1, "warmup": 0, "reference_samples": 16,
           "configs": [{"technique": "hard-sv"}]})");
  const CliRun r =
      run("bench " + dir + "/sweep.json --quiet --cache \"\" --out " + dir + "/b", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json res = nlohmann::json::parse(readText(dir + "/b/results.json"))["results"];
  ASSERT_EQ(res.size(), 2u);
  EXPECT_EQ(res[0]["scene"], "default_r0");
  EXPECT_EQ(res[1]["scene"], "default");
  EXPECT_EQ(res[0]["metrics"]["penumbra"]["pixels"], 0);
  EXPECT_GT(res[1]["metrics"]["penumbra"]["pixels"].get<size_t>(), 0u);
  testing_support::writeText(dir + "/rect.json",
                             R"({"scenes": [{"path": ")" +
                                 testing_support::dataPath("scenes/overlap.json") +
                                 R"(", "light_radius": 0.1}], "sizes": [[8, 8]],
           "configs": [{"technique": "hard-sv"}]})");
  const CliRun rect = run("bench " + dir + "/rect.json --quiet --out " + dir + "/r", dir);
  EXPECT_EQ(rect.code, 2);
  EXPECT_NE(rect.err.find("has a rect light, which has no radius"), std::string::npos) << rect.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/r"));
}

// One case through one technique: the report's files and its verdicts; bad
// requests are exit 2 with nothing written.
TEST(CliStress, OneCaseWritesItsReportAndBadRequestsWriteNothing) {
  const std::string dir = testing_support::scratchDir();
  const CliRun r =
      run("stress --only open_mesh --technique wedge02 --size 24 --samples 16 --quiet "
          "--cache \"\" --out " +
              dir + "/s",
          dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(readText(dir + "/s/stress.json"));
  ASSERT_EQ(doc["cases"].size(), 2u);  // the control, then the case asked for
  EXPECT_EQ(doc["cases"][0]["case"], "plate");
  EXPECT_EQ(doc["cases"][1]["case"], "open_mesh");
  // wedge02, buffer=float32 and umbra=hard, each with its twin.
  ASSERT_EQ(doc["cases"][1]["rows"].size(), 6u);
  EXPECT_EQ(doc["cases"][1]["rows"][0]["config"], "wedge02");
  EXPECT_EQ(doc["cases"][1]["rows"][1]["config"], "wedge02 arithmetic=exact");
  EXPECT_EQ(doc["cases"][1]["rows"][0]["range_check"], "clamp counters");
  EXPECT_EQ(doc["bugs"], 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/s/sheets/open_mesh.png"));
  // Each row is judged against its own configuration's error on the control.
  EXPECT_EQ(doc["cases"][1]["rows"][3]["control_rmse"],
            doc["cases"][0]["rows"][3]["error"]["receivers"]["rmse"]);
  // The artifact list counts the case's verdicts as stress.json has them.
  int alg = 0, prec = 0;
  for (const nlohmann::json& row : doc["cases"][1]["rows"]) {
    alg += row["verdict"] == "algorithm";
    prec += row["verdict"] == "precision";
  }
  ASSERT_GT(alg + prec, 0);  // an open cup: the wedges' counts do not close
  const std::string report = readText(dir + "/s/report.md");
  const std::string line = "- `wedge02`: alg " + std::to_string(alg) + "/6, prec " +
                           std::to_string(prec) + "/6; `wedge02` ";
  const size_t list = report.find("## Artifacts by case");
  ASSERT_NE(list, std::string::npos);
  EXPECT_NE(report.find("**open_mesh**\n\n" + line, list), std::string::npos) << report;
  const CliRun bad = run("stress --only open_mseh --out " + dir + "/b", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("did you mean open_mesh"), std::string::npos) << bad.err;
  const CliRun tech = run("stress --technique wedge03 --out " + dir + "/b", dir);
  EXPECT_EQ(tech.code, 2);
  EXPECT_NE(tech.err.find("--technique wedge03: no such technique"), std::string::npos) << tech.err;
  const CliRun curves = run("stress --curves --only plate --out " + dir + "/b", dir);
  EXPECT_EQ(curves.code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/b"));
}

}  // namespace

namespace {

// compare on two folders judges every light, then pools them; folders with
// different light counts are refused with both counts named.
TEST(CliCompare, TwoFoldersJudgeEveryLight) {
  const std::string dir = testing_support::scratchDir();
  const std::string rgb = testing_support::dataPath("scenes/textured_rgb.json");
  ASSERT_EQ(
      run("render " + rgb + " --technique hard-sv --size 24x24 --quiet --out " + dir + "/a", dir)
          .code,
      0);
  ASSERT_EQ(
      run("render " + rgb +
              " --technique ssv03 --set program=analytic --size 24x24 --quiet --out " + dir + "/b",
          dir)
          .code,
      0);
  const CliRun r = run("compare " + dir + "/a " + dir + "/b --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["lights"].size(), 3u);
  EXPECT_EQ(j["visibility"]["receivers"]["pixels"].get<size_t>(),
            3 * j["lights"][0]["receivers"]["pixels"].get<size_t>());
  const std::string one = testing_support::dataPath("scenes/default.json");
  ASSERT_EQ(
      run("render " + one + " --technique hard-sv --size 24x24 --quiet --out " + dir + "/c", dir)
          .code,
      0);
  const CliRun bad = run("compare " + dir + "/a " + dir + "/c", dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("has 3 light(s), " + dir + "/c has 1"), std::string::npos) << bad.err;
}

// reference --out writes the receiver mask beside V, so compare of a
// render against it counts the receivers only (the bench's pixels, not the
// background); the thresholds set the exit code and say why on stderr.
TEST(CliCompare, TheReferencesMaskCountsOnlyReceiversAndThresholdsSetTheExitCode) {
  const std::string dir = testing_support::scratchDir();
  const std::string scene = dataPath("scenes/default.json");
  ASSERT_EQ(run("render " + scene + " -t hard-sv --size 32x32 -q --out " + dir + "/r", dir).code,
            0);
  ASSERT_EQ(
      run("reference " + scene + " --samples 16 --size 32x32 --cache '' -q --out " + dir + "/ref",
          dir)
          .code,
      0);
  const pipeline::ImageF ref = pipeline::readImageF(dir + "/ref/V_reference.exr");
  ASSERT_EQ(ref.channels, 2);
  size_t receivers = 0;
  for (int i = 0; i < ref.width * ref.height; ++i)
    receivers += ref.pixels[2 * i + 1] != 0.0f;
  EXPECT_GT(receivers, 100u);
  EXPECT_LT(receivers, 32u * 32u);  // the sky is no receiver
  CliRun r = run("compare " + dir + "/r/V.exr " + dir + "/ref/V_reference.exr --json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["visibility"]["receivers"]["pixels"].get<size_t>(), receivers);
  EXPECT_GT(j["visibility"]["receivers"]["differing"].get<size_t>(), 0u);
  r = run("compare " + dir + "/r " + dir + "/ref --max-rmse 0.001", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("receivers RMSE"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is above --max-rmse 0.001"), std::string::npos) << r.err;
  r = run("compare " + dir + "/r " + dir + "/ref --max-rmse 1 --max-abs 1", dir);
  EXPECT_EQ(r.code, 0) << r.err;
  r = run("compare " + dir + "/r/V.exr " + dir + "/ref/V_reference.exr --max-abs 0", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("max |dV|"), std::string::npos) << r.err;
  // A reference (V and mask) as A, file or folder: judged by its V.
  for (const std::string& ref_a : {dir + "/ref/V_reference.exr", dir + "/ref"}) {
    const std::string b = ref_a.ends_with(".exr") ? ref_a : dir + "/ref";
    r = run("compare " + ref_a + " " + b + " --json --max-abs 0", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["visibility"]["receivers"]["pixels"].get<size_t>(),
              receivers);
  }
}

// Every V.exr says which frame it is (scene, camera, light, size): two of
// different frames are refused with exit 2, file or folder, and the same
// frame rendered by two techniques compares.
TEST(CliCompare, ImagesOfDifferentFramesAreRefused) {
  const std::string dir = testing_support::scratchDir();
  const std::string one = dataPath("scenes/default.json"), other = dataPath("scenes/cylinder.json");
  for (const auto& [scene, out] : {std::pair{one, "a"}, std::pair{other, "b"}}) {
    ASSERT_EQ(
        run("render " + scene + " -t hard-sv --size 32x32 -q --out " + dir + "/" + out, dir).code,
        0);
  }
  ASSERT_EQ(run("render " + one + " -t wedge02 --size 32x32 -q --out " + dir + "/w", dir).code, 0);
  EXPECT_EQ(pipeline::readImageTag(dir + "/a/V.exr", pipeline::kFrameAttribute).size(), 16u);
  EXPECT_EQ(pipeline::readImageTag(dir + "/a/V.exr", pipeline::kFrameAttribute),
            pipeline::readImageTag(dir + "/w/V.exr", pipeline::kFrameAttribute));
  EXPECT_EQ(run("compare " + dir + "/a " + dir + "/w", dir).code, 0);
  for (const std::string& suffix : {std::string("/V.exr"), std::string()}) {
    const CliRun r = run("compare " + dir + "/a" + suffix + " " + dir + "/b" + suffix, dir);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("(another scene, camera, light or size)"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

// --twin splits the error: precision (A against the twin, on B's penumbra)
// and algorithm (the twin against B) are the metrics compareVisibility
// gives for those pairs, per light and pooled; --images writes the three
// signed difference maps per light. A twin of another size is exit 2 with
// nothing written.
TEST(CliCompare, TheTwinSplitsTheErrorIntoPrecisionAndAlgorithm) {
  const std::string dir = testing_support::scratchDir();
  const std::string scene = testing_support::dataPath("scenes/overlap.json");
  auto render = [&](const std::string& what, const std::string& out) {
    ASSERT_EQ(run("render " + scene + " " + what + " --quiet --out " + dir + "/" + out, dir).code,
              0);
  };
  render("-t ssv03 --size 32x32", "emulated");
  render("-t ssv03 --set arithmetic=exact --size 32x32", "twin");
  render("-t accum --set samples=256 --size 32x32", "ref");  // a stand-in reference
  render("-t ssv03 --set arithmetic=exact --size 16x16", "small");
  const CliRun r = run("compare " + dir + "/emulated " + dir + "/ref --twin " + dir +
                           "/twin --images " + dir + "/img --json",
                       dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  auto values = [&](const std::string& d) {
    return pipeline::readImageF(dir + "/" + d + "/V.exr").pixels;
  };
  const std::vector<float> e = values("emulated"), t = values("twin"), ref = values("ref");
  const std::vector<uint8_t> all(e.size(), 1);
  EXPECT_EQ(j["precision"], pipeline::compareVisibility(e, t, all, ref).json());
  EXPECT_EQ(j["algorithm"], pipeline::compareVisibility(t, ref, all).json());
  EXPECT_EQ(j["lights"][0]["error"], pipeline::compareVisibility(e, ref, all).json());
  EXPECT_GT(j["precision"]["penumbra"]["pixels"].get<size_t>(), 20u);
  for (const char* f : {"light0_error.png", "light0_precision.png", "light0_algorithm.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/img/" + f)) << f;
  const CliRun bad = run("compare " + dir + "/emulated " + dir + "/ref --twin " + dir +
                             "/small --images " + dir + "/img2",
                         dir);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("not a visibility buffer of"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/img2"));
}

}  // namespace
