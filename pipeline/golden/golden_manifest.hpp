// The list of golden cases in a golden folder: DIR/manifest.json names how
// each golden frame is made (scene, technique, size, parameters), either one
// by one under "cases" or as a "matrix" of scenes x techniques ("all" = every
// technique that exists, so a new technique has no golden until one is
// approved). Scene paths are relative to the manifest. Case names are
// SCENE.TECHNIQUE in a matrix. A case may name an animation "frame" and a
// "precision" preset (reference, d3d11 or llvmpipe: the device's arithmetic,
// raster/precision_model.hpp; a matrix may name one for all its cases).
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
  std::string precision;          // a preset name; "" = the reference model
  nlohmann::json recipe() const;  // what writeGolden stores
};

// InputError for a missing or malformed manifest.
std::vector<GoldenCase> loadGoldenManifest(const std::string& dir);

// The goldens stored in `dir` (NAME.json beside manifest.json, and NAME/
// folders) that none of `cases` names, sorted: what `golden prune` removes.
std::vector<std::string> staleGoldens(const std::string& dir, const std::vector<GoldenCase>& cases);

// Renders the case (threads: 0 = all) and returns its frame's buffers.
std::vector<GoldenBuffer> renderGoldenCase(const GoldenCase& c, int threads);

}  // namespace pipeline
