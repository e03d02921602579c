// The list of golden cases in a golden folder: DIR/manifest.json names how
// each golden frame is made (scene, technique, size, parameters), either one
// by one under "cases" or as a "matrix" of scenes x techniques ("all" = every
// technique that exists, so a new technique has no golden until one is
// approved). Scene paths are relative to the manifest. Case names are
// SCENE.TECHNIQUE in a matrix. A case may name an animation "frame".
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/golden/golden.hpp"

namespace pipeline {

struct GoldenCase {
  std::string name;
  std::string scene;  // resolved path
  std::string technique;
  int width = 0, height = 0;  // 0: the scene's
  std::map<std::string, std::string> set;
  std::optional<int> frame;       // the scene's own when unset
  nlohmann::json recipe() const;  // what writeGolden stores
};

// InputError for a missing or malformed manifest.
std::vector<GoldenCase> loadGoldenManifest(const std::string& dir);

// Renders the case (threads: 0 = all) and returns its frame's buffers.
std::vector<GoldenBuffer> renderGoldenCase(const GoldenCase& c, int threads);

}  // namespace pipeline
