// Golden files: a written golden matches its frame; a changed pixel, a
// changed format, a corrupted or missing golden are each reported clearly,
// with the first differing pixel, the count and the largest difference per
// channel; a missing golden is not created by checking; updating is refused
// in CI unless forced; and the GoogleTest helper reports the same.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "pipeline/frame/technique.hpp"
#include "pipeline/golden/golden.hpp"
#include "pipeline/golden/golden_gtest.hpp"
#include "pipeline/golden/golden_manifest.hpp"
#include "pipeline/golden/golden_report.hpp"
#include "pipeline/io/heat_legend.hpp"
#include "pipeline/io/image_io.hpp"
#include "tests/pipeline/test_paths.hpp"

namespace {

using pipeline::GoldenBuffer;
using pipeline::GoldenCheck;

std::vector<GoldenBuffer> sampleBuffers() {
  raster::ColorSurface rgba(8, 4);
  rgba.clear({10, 20, 30, 255});
  raster::ColorSurface v(8, 4, raster::ColorFormat::R32F);
  v.clearColor(glm::vec4(0.25f));
  raster::ColorSurface li(3, 2, raster::ColorFormat::R16_SINT);
  li.clearInteger(-300);
  raster::ColorSurface counts(3, 2, raster::ColorFormat::R32_UINT);
  counts.clearInteger(4000000000);
  raster::ColorSurface half(2, 2, raster::ColorFormat::RGBA16F);
  half.clearColor(glm::vec4(0.1f, -2.0f, 65504.0f, 1.0f));
  raster::ColorSurface li8(3, 2, raster::ColorFormat::R8_SINT);
  li8.clearInteger(-77);
  return {pipeline::goldenBuffer("lit", rgba),  pipeline::goldenBuffer("V", v),
          pipeline::goldenBuffer("li", li),     pipeline::goldenBuffer("counts", counts),
          pipeline::goldenBuffer("half", half), pipeline::goldenBuffer("li8", li8)};
}

TEST(Golden, WrittenGoldenMatchesAndEveryFormatRoundTrips) {
  const std::string dir = testing_support::scratchDir();
  const auto buffers = sampleBuffers();
  const std::string changes = pipeline::writeGolden(dir, "sample", buffers);
  EXPECT_NE(changes.find("sample/lit: new -> "), std::string::npos) << changes;
  const GoldenCheck c = pipeline::checkGolden(dir, "sample", buffers, dir + "/report");
  EXPECT_EQ(c.status, GoldenCheck::Status::Match) << c.summary();
  EXPECT_FALSE(std::filesystem::exists(dir + "/report"));
  EXPECT_EQ(pipeline::writeGolden(dir, "sample", buffers), "");  // nothing changed
  for (const char* f :
       {"sample.json", "sample/lit.png", "sample/V.exr", "sample/V.png", "sample/li.exr",
        "sample/counts.exr", "sample/half.exr", "sample/li8.exr"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
}

TEST(Golden, OneChangedPixelIsReportedWithItsPlaceCountAndSize) {
  const std::string dir = testing_support::scratchDir();
  auto buffers = sampleBuffers();
  pipeline::writeGolden(dir, "sample", buffers);
  buffers[0].bytes[(2 * 8 + 5) * 4 + 1] = 23;  // lit pixel (5, 2), green 20 -> 23
  float* v = reinterpret_cast<float*>(buffers[1].bytes.data());
  v[7] = 0.5f;    // V pixel (7, 0)
  v[8] = 0.125f;  // V pixel (0, 1)
  // The stored values of the other formats read back exactly: i16, u32, f16.
  buffers[2].bytes[0] = 0;
  buffers[3].bytes[4] = 1;
  buffers[4].bytes[0] = 0;
  const GoldenCheck c = pipeline::checkGolden(dir, "sample", buffers, dir + "/report");
  EXPECT_EQ(c.status, GoldenCheck::Status::Mismatch);
  ASSERT_EQ(c.messages.size(), 5u) << c.summary();
  EXPECT_NE(c.messages[2].find("first at (0, 0): expected (-300), actual (-512)"),
            std::string::npos)
      << c.messages[2];
  EXPECT_NE(c.messages[3].find("first at (1, 0): expected (4000000000), actual (4000000001)"),
            std::string::npos)
      << c.messages[3];
  EXPECT_NE(c.messages[4].find("expected (0.0999755859, -2, 65504, 1)"), std::string::npos)
      << c.messages[4];
  EXPECT_EQ(c.messages[0].substr(0, c.messages[0].find("; images")),
            "sample/lit: 1 of 32 pixels differ; first at (5, 2): expected (10, 20, 30, 255), "
            "actual (10, 23, 30, 255); largest difference per channel (0, 3, 0, 0)");
  EXPECT_EQ(c.messages[1].substr(0, c.messages[1].find("; images")),
            "sample/V: 2 of 32 pixels differ; first at (7, 0): expected (0.25), actual (0.5); "
            "largest difference per channel (0.25)");
  for (const char* f : {"lit.actual.png", "lit.expected.png", "lit.diff.png", "lit.heat.png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/report/sample/" + f)) << f;
}

// heat.png puts every report's differences on one log scale: a pixel that
// differs by 0.125 has one colour whether the largest difference of its
// buffer is 0.125 or 0.25, and a pixel of equal bytes is grey.
TEST(Golden, HeatColoursMeanTheSameDifferenceInEveryReport) {
  const std::string dir = testing_support::scratchDir();
  auto buffers = sampleBuffers();
  pipeline::writeGolden(dir, "sample", buffers);
  auto pixel = [](const pipeline::Image8& img, int x, int y) {
    const size_t i = (static_cast<size_t>(y) * img.width + x) * 3;
    return std::vector<uint8_t>(img.pixels.begin() + i, img.pixels.begin() + i + 3);
  };
  std::vector<std::vector<uint8_t>> at_0_1;
  for (const bool larger : {false, true}) {
    auto changed = buffers;
    float* v = reinterpret_cast<float*>(changed[1].bytes.data());
    v[8] = 0.375f;            // pixel (0, 1): 0.125 from 0.25
    if (larger) v[7] = 0.5f;  // pixel (7, 0): 0.25
    const std::string report = dir + "/report" + std::to_string(larger);
    ASSERT_EQ(pipeline::checkGolden(dir, "sample", changed, report).status,
              GoldenCheck::Status::Mismatch);
    const pipeline::Image8 heat = pipeline::readImage8(report + "/sample/V.heat.png");
    ASSERT_GE(heat.width, pipeline::kMinScaleBarWidth);
    at_0_1.push_back(pixel(heat, 0, 1));
    EXPECT_EQ(pixel(heat, 1, 1), (std::vector<uint8_t>{64, 64, 64}));  // equal bytes
    if (larger) {
      EXPECT_NE(pixel(heat, 7, 0), at_0_1.back());
    }
  }
  EXPECT_EQ(at_0_1[0], at_0_1[1]);
}

TEST(Golden, LayoutChangesAreNamed) {
  const std::string dir = testing_support::scratchDir();
  auto buffers = sampleBuffers();
  pipeline::writeGolden(dir, "sample", buffers);
  raster::ColorSurface narrow(7, 4);
  buffers[0] = pipeline::goldenBuffer("lit", narrow);
  raster::PrecisionModel other = raster::d3d11Model();
  buffers[1] =
      pipeline::goldenBuffer("V", raster::ColorSurface(8, 4, raster::ColorFormat::R32F), other);
  const GoldenCheck c = pipeline::checkGolden(dir, "sample", buffers, "");
  EXPECT_EQ(c.status, GoldenCheck::Status::Mismatch);
  EXPECT_NE(c.summary().find("sample/lit: width is 7, the golden has 8"), std::string::npos)
      << c.summary();
  EXPECT_NE(c.summary().find("sample/V: model is"), std::string::npos) << c.summary();
}

TEST(Golden, MissingGoldenIsReportedNotCreated) {
  const std::string dir = testing_support::scratchDir();
  const GoldenCheck c = pipeline::checkGolden(dir, "nothing", sampleBuffers(), dir + "/report");
  EXPECT_EQ(c.status, GoldenCheck::Status::Missing);
  EXPECT_NE(c.summary().find("nothing: no golden " + dir + "/nothing.json"), std::string::npos);
  EXPECT_NE(c.summary().find("penumbra golden update DIR --only nothing"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir + "/nothing.json"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/nothing"));
}

TEST(Golden, CorruptedGoldensFailClearly) {
  const std::string dir = testing_support::scratchDir();
  auto buffers = sampleBuffers();
  pipeline::writeGolden(dir, "sample", buffers);
  // Stored values that no longer match their recorded hash.
  buffers[1].bytes[0] ^= 1;
  pipeline::writeGolden(dir, "other", buffers);
  std::filesystem::copy_file(dir + "/other/V.exr", dir + "/sample/V.exr",
                             std::filesystem::copy_options::overwrite_existing);
  buffers[1].bytes[0] ^= 3;
  GoldenCheck c = pipeline::checkGolden(dir, "sample", buffers, "");
  EXPECT_EQ(c.status, GoldenCheck::Status::Corrupt);
  EXPECT_NE(c.summary().find("sample/V: corrupt golden: " + dir + "/sample/V.exr"),
            std::string::npos)
      << c.summary();
  // A truncated JSON file.
  testing_support::writeText(dir + "/sample.json", "{\"buffers\": [");
  c = pipeline::checkGolden(dir, "sample", buffers, "");
  EXPECT_EQ(c.status, GoldenCheck::Status::Corrupt);
  EXPECT_EQ(c.summary().rfind("sample: corrupt golden " + dir + "/sample.json", 0), 0u)
      << c.summary();
}

// The frame still matches the recorded hash, but the stored image a reviewer
// looks at was edited (one value of the EXR, then one byte of the PNG): the
// check reads and verifies the stored files every time, not only on a
// mismatch.
TEST(Golden, AStoredImageEditedBehindItsHashFailsEvenWhenTheFrameMatches) {
  const std::string dir = testing_support::scratchDir();
  auto buffers = sampleBuffers();
  pipeline::writeGolden(dir, "sample", buffers);
  ASSERT_EQ(pipeline::checkGolden(dir, "sample", buffers, "").status, GoldenCheck::Status::Match);
  auto edited = buffers;
  edited[1].bytes[0] ^= 1;
  edited[0].bytes[5] ^= 1;
  pipeline::writeGolden(dir, "edited", edited);
  for (const char* file : {"V.exr", "lit.png"}) {
    const std::string stored = dir + "/sample/" + std::string(file);
    const std::string saved = stored + ".saved";
    std::filesystem::copy_file(stored, saved);
    std::filesystem::copy_file(dir + "/edited/" + std::string(file), stored,
                               std::filesystem::copy_options::overwrite_existing);
    const GoldenCheck c = pipeline::checkGolden(dir, "sample", buffers, "");
    EXPECT_EQ(c.status, GoldenCheck::Status::Corrupt) << file;
    EXPECT_NE(c.summary().find("corrupt golden: " + stored), std::string::npos) << c.summary();
    std::filesystem::rename(saved, stored);
  }
  EXPECT_EQ(pipeline::checkGolden(dir, "sample", buffers, "").status, GoldenCheck::Status::Match);
}

TEST(Golden, UpdatesAreRefusedInCiUnlessForced) {
  ::setenv("CI", "true", 1);
  EXPECT_FALSE(pipeline::goldenUpdateAllowed(false));
  EXPECT_TRUE(pipeline::goldenUpdateAllowed(true));
  ::setenv("CI", "false", 1);
  EXPECT_TRUE(pipeline::goldenUpdateAllowed(false));
  ::unsetenv("CI");
  EXPECT_TRUE(pipeline::goldenUpdateAllowed(false));
}

TEST(GoldenGtest, HelperPassesOnAMatchFailsOnAMismatchAndUpdatesOnRequest) {
  const std::string dir = testing_support::scratchDir();
  pipeline::golden_testing::goldenDirectory() = dir;
  raster::ColorSurface s(4, 4);
  s.clear({1, 2, 3, 4});
  EXPECT_NONFATAL_FAILURE(EXPECT_MATCHES_GOLDEN(s, "surface"), "surface: no golden");
  ::setenv("PENUMBRA_UPDATE_GOLDENS", "1", 1);
  ::setenv("CI", "true", 1);
  EXPECT_NONFATAL_FAILURE(EXPECT_MATCHES_GOLDEN(s, "surface"), "refusing to update golden surface");
  ::unsetenv("CI");
  EXPECT_MATCHES_GOLDEN(s, "surface");  // writes it
  ::unsetenv("PENUMBRA_UPDATE_GOLDENS");
  EXPECT_MATCHES_GOLDEN(s, "surface");
  s.row(3)[3 * 4] = 9;
  EXPECT_NONFATAL_FAILURE(EXPECT_MATCHES_GOLDEN(s, "surface"),
                          "surface/color: 1 of 16 pixels differ; first at (3, 3)");
  pipeline::golden_testing::goldenDirectory().clear();
}

TEST(GoldenReport, XmlEscapeKeepsTheTextAndDropsWhatXmlCannotHold) {
  EXPECT_EQ(pipeline::xmlEscape(R"(a<b>&"c" 'd')"), "a&lt;b&gt;&amp;&quot;c&quot; &apos;d&apos;");
  EXPECT_EQ(pipeline::xmlEscape(std::string("x\x01y\tz\n")), "xy\tz\n");
  pipeline::GoldenReport r;
  r.dir = "g";
  r.cases = {{0, "a", "ok", {}, 0.5},
             {1, "b<", "mismatch", {"b</V0: 3 of 16 pixels differ"}, 0.25}};
  EXPECT_EQ(r.failures(), 1);
  EXPECT_EQ(r.errors(), 0);
  const std::string x = r.junit();
  EXPECT_NE(
      x.find(
          R"(<testsuite name="penumbra golden g" tests="2" failures="1" errors="0" time="0.750">)"),
      std::string::npos)
      << x;
  EXPECT_NE(x.find(R"(<testcase classname="golden" name="a" time="0.500"/>)"), std::string::npos);
  EXPECT_NE(x.find(R"(<failure type="mismatch" message="b&lt;/V0: 3 of 16 pixels differ">)"),
            std::string::npos)
      << x;
}

TEST(GoldenManifest, MatrixExpandsToEveryTechniqueOnEveryScene) {
  const auto cases = pipeline::loadGoldenManifest(testing_support::dataPath("golden"));
  // The matrix (SCENE.TECHNIQUE), then the named cases (SCENE.TECHNIQUE-VARIANT).
  size_t named = 0;
  for (const pipeline::GoldenCase& c : cases)
    named += c.name.substr(c.name.find('.') + 1) != c.technique;
  EXPECT_EQ(named, 106u);
  EXPECT_EQ(cases.size() - named, 10u * pipeline::techniques().size());
  EXPECT_EQ(cases[1].name, "default.hard-sv");
  EXPECT_EQ(cases[1].width, 128);
  EXPECT_TRUE(std::filesystem::exists(cases[1].scene)) << cases[1].scene;
}

}  // namespace
