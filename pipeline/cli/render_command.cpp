// penumbra render: one scene, one technique; writes lit.png, V.exr (one per
// light), a V heat map and stats.json, and with --trace-pixel the pixel's
// history as a table on stdout and trace.json.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include "pipeline/cli/commands.hpp"
#include "pipeline/cli/progress.hpp"
#include "pipeline/cli/warm_heap.hpp"
#include "pipeline/frame/frame_id.hpp"
#include "pipeline/frame/render.hpp"
#include "pipeline/io/atomic_file.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/heat_legend.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/io/trace_json.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/scene.hpp"
#include "raster/device.hpp"
#include "raster/precision_model.hpp"

namespace cli {

using pipeline::InputError;

namespace {

// "AsepB" with A and B of 1 to 6 decimal digits; false otherwise.
bool parseTwo(const std::string& text, char sep, int& a, int& b) {
  const size_t p = text.find(sep);
  auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 6 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (p == std::string::npos || !digits(text.substr(0, p)) || !digits(text.substr(p + 1))) {
    return false;
  }
  a = std::stoi(text.substr(0, p));
  b = std::stoi(text.substr(p + 1));
  return true;
}

}  // namespace

std::pair<int, int> parseSize(const std::string& text) {
  int w = 0, h = 0;
  if (!parseTwo(text, 'x', w, h)) {
    throw InputError("--size " + text + ": expected WIDTHxHEIGHT, such as 512x512");
  }
  if (w < 1 || h < 1 || w > pipeline::kMaxSceneSize || h > pipeline::kMaxSceneSize) {
    throw InputError("--size " + text + ": each side must be in [1, " +
                     std::to_string(pipeline::kMaxSceneSize) + "]");
  }
  return {w, h};
}

namespace {

std::pair<int, int> parsePixel(const std::string& text) {
  int x = 0, y = 0;
  if (!parseTwo(text, ',', x, y)) {
    throw InputError("--trace-pixel " + text + ": expected X,Y such as 200,310");
  }
  return {x, y};
}

// What an earlier render into the same folder left that this one does not
// write: the V of lights past this scene's count (a folder compare would
// count them as lights) and a pixel trace.
void removeStaleOutputs(const std::string& out, size_t lights, bool traced) {
  std::error_code ec;
  for (size_t i = std::max<size_t>(lights, 1);; ++i) {
    const std::string base = out + "/V" + std::to_string(i);
    if (!std::filesystem::exists(base + ".exr", ec)) break;
    std::filesystem::remove(base + ".exr", ec);
    std::filesystem::remove(base + "_heat.png", ec);
  }
  if (!traced) std::filesystem::remove(out + "/trace.json", ec);
}

void writeText(const std::string& path, const std::string& text) {
  pipeline::writeFileAtomically(path, std::span<const char>(text.data(), text.size()));
}

// --repeat: the frame's seconds and each pass's, one entry per frame, the
// first frame's (the cold one) first. The later frames run the same passes:
// the pipeline is deterministic, so a different list is a bug.
struct RepeatTimes {
  std::vector<double> frames;
  std::vector<std::vector<double>> passes;

  void add(const pipeline::RenderResult& r) {
    if (passes.empty()) passes.resize(r.passes.size());
    if (passes.size() != r.passes.size()) {
      throw std::logic_error("render --repeat: a later frame ran a different number of passes");
    }
    frames.push_back(r.seconds);
    for (size_t i = 0; i < r.passes.size(); ++i)
      passes[i].push_back(r.passes[i].seconds);
  }

  void addTo(nlohmann::json& stats) const {
    stats["frame_seconds"] = frames;
    for (size_t i = 0; i < passes.size(); ++i)
      stats["passes"][i]["seconds_per_frame"] = passes[i];
  }

  // The median of the frames after the first (the first when there is one).
  double warmMedian() const {
    std::vector<double> warm(frames.begin() + (frames.size() > 1 ? 1 : 0), frames.end());
    std::sort(warm.begin(), warm.end());
    return warm[warm.size() / 2];
  }
};

}  // namespace

int runRender(const RenderArgs& args) {
  raster::startWorkerThreads(args.common.threads);  // while the scene loads
  WarmHeap heap;                                    // faulted in while it loads
  // Everything is validated before the first byte is written.
  const pipeline::Scene scene = pipeline::loadScene(args.scene, args.frame);
  pipeline::RenderOptions options;
  options.technique = args.technique;
  options.threads = args.common.threads;
  options.dump_dir = args.dump_dir;
  if (!args.common.size.empty()) {
    std::tie(options.width, options.height) = parseSize(args.common.size);
  }
  for (const std::string& s : args.sets) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--set " + s + ": expected name=value");
    }
    std::string name = s.substr(0, eq);
    const size_t dot = name.find('.');
    if (dot != std::string::npos) {
      if (name.substr(0, dot) != args.technique) {
        throw InputError("--set " + s + ": a parameter of " + name.substr(0, dot) +
                         ", but the technique is " + args.technique);
      }
      name = name.substr(dot + 1);
    }
    options.overrides[name] = s.substr(eq + 1);
  }
  if (!args.precision.empty()) {
    const std::optional<raster::PrecisionModel> model = raster::presetModel(args.precision);
    if (!model) {
      throw InputError("--precision " + args.precision + ": expected reference, d3d11 or llvmpipe");
    }
    options.precision = *model;
  }
  if (args.integer_overflow == "wrap") {
    options.precision.integer_overflow = raster::IntegerOverflow::Wrap;
  } else if (args.integer_overflow == "saturate") {
    options.precision.integer_overflow = raster::IntegerOverflow::Saturate;
  } else if (!args.integer_overflow.empty()) {
    throw InputError("--integer-overflow " + args.integer_overflow + ": expected saturate or wrap");
  }
  const int w = options.width > 0 ? options.width : scene.width;
  const int h = options.height > 0 ? options.height : scene.height;
  std::optional<raster::PixelTrace> trace;
  if (!args.trace_pixel.empty()) {
    const auto [x, y] = parsePixel(args.trace_pixel);
    if (x >= w || y >= h) {
      throw InputError("--trace-pixel " + args.trace_pixel + ": outside the " + std::to_string(w) +
                       "x" + std::to_string(h) + " image");
    }
    trace.emplace(x, y);
    options.trace = &*trace;
  }
  Progress progress("render " + args.technique, 0, args.common.quiet);
  options.on_pass = [&](const std::string& pass) { progress.step(pass); };

  heap.ready();
  const pipeline::RenderResult r = pipeline::render(scene, options);
  RepeatTimes times;
  times.add(r);
  options.on_pass = nullptr;
  options.trace = nullptr;  // the trace is the first frame's
  for (int i = 1; i < args.repeat; ++i)
    times.add(pipeline::render(scene, options));
  progress.done();

  const std::string& out = args.common.out_dir;
  std::filesystem::create_directories(out);
  removeStaleOutputs(out, r.visibility.size(), trace.has_value());
  pipeline::writePng(out + "/lit.png", pipeline::surfaceBytes(*r.lit));
  for (size_t i = 0; i < r.visibility.size(); ++i) {
    const std::string suffix = i == 0 ? "" : std::to_string(i);
    const pipeline::ImageF v = pipeline::surfaceValues(*r.visibility[i]);
    pipeline::writeExr(out + "/V" + suffix + ".exr", v,
                       {{pipeline::kFrameAttribute,
                         pipeline::frameId(scene, static_cast<int>(i), r.width, r.height)}});
    pipeline::writePng(
        out + "/V" + suffix + "_heat.png",
        pipeline::withScaleBar(pipeline::heatMap(v, 0, 0.0f, 1.0f), pipeline::unitScale()));
  }
  nlohmann::json stats = pipeline::renderStats(scene, r);
  if (args.repeat > 1) times.addTo(stats);
  writeText(out + "/stats.json", stats.dump(2) + "\n");
  if (trace) {
    std::fputs(trace->table().c_str(), stdout);
    writeText(out + "/trace.json", pipeline::traceJson(*trace).dump(2) + "\n");
  }
  if (!args.common.quiet) {
    std::printf("%s: %s at %dx%d, %d threads, %.1f ms; wrote %s/lit.png, V.exr, stats.json\n",
                scene.name.empty() ? scene.path.c_str() : scene.name.c_str(), r.technique.c_str(),
                r.width, r.height, r.threads, r.seconds * 1e3, out.c_str());
    if (args.repeat > 1) {
      std::printf("%d frames: the first %.1f ms, the later ones' median %.1f ms\n", args.repeat,
                  r.seconds * 1e3, times.warmMedian() * 1e3);
    }
  }
  return 0;
}

}  // namespace cli
