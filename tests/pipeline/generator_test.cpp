// The shipped meshes and scenes are the generator's output, byte for byte:
// penumbra_make_scenes run afresh reproduces every file in data/meshes and
// data/scenes (so they cannot drift from the code that documents them).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "tests/pipeline/test_paths.hpp"

#ifndef PENUMBRA_MAKE_SCENES
#error "the build defines PENUMBRA_MAKE_SCENES"
#endif

namespace {

TEST(Generator, ReproducesEveryShippedFile) {
  const std::string dir = testing_support::scratchDir();
  const std::string cmd =
      std::string(PENUMBRA_MAKE_SCENES) + " " + testing_support::dataPath("sources") + " " + dir;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  int compared = 0;
  for (const char* sub : {"meshes", "scenes"}) {
    for (const auto& e : std::filesystem::directory_iterator(testing_support::dataPath(sub))) {
      const std::string name = e.path().filename().string();
      EXPECT_EQ(testing_support::readText(dir + "/" + sub + "/" + name),
                testing_support::readText(e.path().string()))
          << sub << "/" << name << " differs from a fresh penumbra_make_scenes run";
      ++compared;
    }
    for (const auto& e : std::filesystem::directory_iterator(dir + "/" + sub)) {
      EXPECT_TRUE(std::filesystem::exists(testing_support::dataPath(sub) + "/" +
                                          e.path().filename().string()))
          << "the generator writes " << e.path().filename() << ", which is not committed";
    }
  }
  // 9 meshes; 23 scene files: 18 scenes (textured, textured_rgb, animated,
  // stacked, disk, translucent, false_boundary, wide_light, fork and grille
  // among them) and 5 emission images.
  EXPECT_EQ(compared, 9 + 23);
}

}  // namespace
