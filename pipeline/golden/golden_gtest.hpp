// GoogleTest helpers for golden images (golden.hpp), for penumbra's own
// tests and for consumers of the package:
//
//   EXPECT_MATCHES_GOLDEN(frame_or_buffer, "name");
//
// compares a RenderResult, a ColorSurface, a GoldenBuffer or a vector of
// them with the golden `name` in the golden folder: $PENUMBRA_GOLDEN_DIR, or
// pipeline::golden_testing::goldenDirectory() set by the test program. A
// mismatch fails with the report of checkGolden (first differing pixel,
// count, largest difference per channel) and writes its images under
// $PENUMBRA_GOLDEN_REPORT_DIR (default: <temp>/penumbra-golden-report).
// With PENUMBRA_UPDATE_GOLDENS=1 the golden is written instead (refused when
// CI=true unless PENUMBRA_FORCE_UPDATE=1). A missing golden is a failure,
// never created silently.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/frame/render.hpp"
#include "pipeline/golden/golden.hpp"

namespace pipeline::golden_testing {

inline std::string& goldenDirectory() {
  static std::string dir;
  return dir;
}

inline std::string envOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::string(v) : fallback;
}

inline ::testing::AssertionResult matchesGolden(const std::vector<GoldenBuffer>& buffers,
                                                const std::string& name) {
  const std::string dir = envOr("PENUMBRA_GOLDEN_DIR", goldenDirectory());
  if (dir.empty()) {
    return ::testing::AssertionFailure() << "no golden folder: set PENUMBRA_GOLDEN_DIR or "
                                            "pipeline::golden_testing::goldenDirectory()";
  }
  if (envOr("PENUMBRA_UPDATE_GOLDENS", "") == "1") {
    if (!goldenUpdateAllowed(envOr("PENUMBRA_FORCE_UPDATE", "") == "1")) {
      return ::testing::AssertionFailure()
             << "refusing to update golden " << name
             << " in CI (CI=true); set PENUMBRA_FORCE_UPDATE=1 to force";
    }
    const std::string changes = writeGolden(dir, name, buffers);
    std::printf("%s", changes.empty() ? ("unchanged " + name + "\n").c_str() : changes.c_str());
    return ::testing::AssertionSuccess();
  }
  const std::string report =
      envOr("PENUMBRA_GOLDEN_REPORT_DIR",
            (std::filesystem::temp_directory_path() / "penumbra-golden-report").string());
  const GoldenCheck check = checkGolden(dir, name, buffers, report);
  if (check.status == GoldenCheck::Status::Match) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << check.summary();
}

inline ::testing::AssertionResult matchesGolden(const GoldenBuffer& buffer,
                                                const std::string& name) {
  return matchesGolden(std::vector<GoldenBuffer>{buffer}, name);
}

inline ::testing::AssertionResult matchesGolden(const raster::ColorSurface& surface,
                                                const std::string& name) {
  return matchesGolden(goldenBuffer("color", surface), name);
}

inline ::testing::AssertionResult matchesGolden(const RenderResult& frame,
                                                const std::string& name) {
  return matchesGolden(goldenBuffers(frame), name);
}

}  // namespace pipeline::golden_testing

#define EXPECT_MATCHES_GOLDEN(value, name) \
  EXPECT_TRUE(::pipeline::golden_testing::matchesGolden((value), (name)))
#define ASSERT_MATCHES_GOLDEN(value, name) \
  ASSERT_TRUE(::pipeline::golden_testing::matchesGolden((value), (name)))
