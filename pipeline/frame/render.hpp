// One frame of a scene with one technique: the depth prepass (every object,
// D24 + S8), the technique's passes per light into that light's visibility
// buffer V (R32F, cleared to 1), then the shading pass (depth EQUAL,
// Blinn-Phong with V, shaders_cpp/lighting.hpp) into an RGBA8 image cleared
// to the background. Every pass is timed and counted (PassLog); the result
// carries the buffers and what they cost in memory. Same bytes for any
// thread count.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/frame/pass_log.hpp"
#include "pipeline/scene/scene.hpp"
#include "raster/pixel_trace.hpp"
#include "raster/precision_model.hpp"
#include "raster/surface.hpp"

namespace pipeline {

struct RenderOptions {
  std::string technique = "hard-sv";
  int width = 0, height = 0;                     // 0: the scene's resolution
  std::map<std::string, std::string> overrides;  // --set name=value
  std::string overrides_from = "--set";          // where they were written
  int threads = 0;                               // 0: all hardware threads
  int tile_size = 0;     // the device's tiles (a power of two in [8, 256]); 0: its default
  std::string dump_dir;  // --dump-passes
  raster::PixelTrace* trace = nullptr;                          // --trace-pixel
  raster::PrecisionModel precision = raster::referenceModel();  // the device's arithmetic
  std::function<void(const std::string&)> on_pass;              // called as each pass begins
};

struct RenderResult {
  std::string technique;
  nlohmann::json params;
  int width = 0, height = 0, threads = 0;
  std::unique_ptr<raster::ColorSurface> lit;                      // RGBA8
  std::vector<std::unique_ptr<raster::ColorSurface>> visibility;  // R32F, one per light
  // Per light: the per-sample direct-light factors (RGBA32F) when the
  // technique lit each sample itself (dcs08 lighting=per_sample), else null.
  std::vector<std::unique_ptr<raster::ColorSurface>> direct;
  std::vector<PassRecord> passes;
  std::vector<BufferInfo> buffers;
  double seconds = 0.0;         // all passes
  std::string precision_model;  // raster::describe() of the device's model
};

// Throws InputError for an unknown technique, bad parameters or size.
RenderResult render(const Scene& scene, const RenderOptions& options);

// stats.json: scene, technique, parameters, size, threads, per-pass time,
// draws and counters, total time, memory per buffer.
nlohmann::json renderStats(const Scene& scene, const RenderResult& result);

}  // namespace pipeline
