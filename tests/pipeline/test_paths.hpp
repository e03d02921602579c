// What the pipeline tests share: paths into the repository's data/, a
// scratch folder per test, small file helpers, the default scene loaded
// once, and the FNV-1a hash the goldens use (pipeline/golden/fnv1a.hpp).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/golden/fnv1a.hpp"
#include "pipeline/scene/data_dir.hpp"
#include "pipeline/scene/scene.hpp"

namespace testing_support {

inline std::string dataPath(const std::string& rel) {
  return pipeline::dataDirectory() + "/" + rel;
}

// A folder named after the running test, under the system's temp dir and
// a folder of this test binary's own (so that two builds' suites running at
// once on one machine never share one); emptied unless wipe is false.
inline std::string scratchDir(bool wipe = true) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  static const std::string binary = [] {
    char hex[20];
    const std::string exe = std::filesystem::canonical("/proc/self/exe").string();
    std::snprintf(hex, sizeof hex, "%016llx",
                  static_cast<unsigned long long>(pipeline::fnv1a(exe.data(), exe.size())));
    return std::string(hex);
  }();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "penumbra_tests" /
                                    binary /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  if (wipe) std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

using pipeline::fnv1a;

inline const pipeline::Scene& defaultScene() {
  static const pipeline::Scene s = pipeline::loadScene(dataPath("scenes/default.json"));
  return s;
}

}  // namespace testing_support
