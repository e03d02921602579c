// flood04's parameters, parsed once: the shadow maps', the buffers' formats,
// how V comes from a line (analytic or the coverage texture), the flood's
// limits and the margin of the enlarged image. Bad values are InputErrors.
#pragma once

#include <string>

#include "pipeline/frame/technique.hpp"
#include "pipeline/passes/cube_shadow_maps.hpp"

namespace pipeline {

struct FloodOptions {
  CubeShadowMapOptions maps;
  raster::ColorFormat coords = raster::ColorFormat::RGBA32F;
  raster::ColorFormat visibility = raster::ColorFormat::RGBA8_UNORM;
  bool table = true;  // the coverage texture; false: the analytic cap
  int table_size = 64;
  raster::ColorFormat table_format = raster::ColorFormat::R8_UNORM;
  bool table_bilinear = true;
  int passes = 20;     // at most (converged) or exactly (fixed)
  bool fixed = false;  // run every pass even when nothing spreads
  bool skip = true;    // draw a pass only over the pixels that can change
  int margin = 8;      // pixels on each side of the enlarged image
  bool verify = true;  // boundary verification against the map's silhouettes
  float silhouette_gap = 0.05f;
  bool exact = false;  // the twin

  static std::vector<ParamSpec> specs();
  // `width` x `height`: the frame's, for the margin's check.
  static FloodOptions parse(const ParamValues& params, int width, int height);
};

// Why the flood stopped, for stats.json's `stop` note (the emulated passes
// and the twin alike): `new_per_pass` holds the pixels each pass processed.
std::string floodStopNote(const FloodOptions& options, const std::vector<uint64_t>& new_per_pass);

// The new pixels of each pass as a list ("1823, 1404, ..."; "none").
std::string floodPassList(const std::vector<uint64_t>& new_per_pass);

}  // namespace pipeline
