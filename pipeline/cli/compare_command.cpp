// penumbra compare A B: the error metrics of image or buffer A against B;
// of two render or reference folders, every light's V and all of them
// pooled. With --twin T (three folders: a paper technique's render, the
// reference, and the same technique's arithmetic=exact render) the error
// is split: precision = A against T and algorithm = T against B, both on
// B's penumbra; --images DIR writes each light's differences as signed heat
// maps. B's receiver mask (a reference's second channel) limits every
// metric to the receivers; --max-rmse / --max-abs on the receivers set exit
// code 1 (for CI).
#include <cstdio>
#include <filesystem>

#include "pipeline/cli/commands.hpp"
#include "pipeline/frame/build_info.hpp"
#include "pipeline/frame/frame_id.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/heat_legend.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/scene/input_error.hpp"

namespace cli {

using pipeline::InputError;

namespace {

void printStats(const char* name, const pipeline::ErrorStats& s) {
  std::printf(
      "%-10s %8zu px  %8zu differ  rmse %.6f  mae %.6f  max %.6f  p99 %.6f  >1/255 %.4f  >1/32 "
      "%.4f\n",
      name, s.pixels, s.differing, s.rmse, s.mae, s.max_abs, s.p99, s.over_1_255, s.over_1_32);
}

// 1 when the receivers' error passes a threshold (each one said on stderr), else 0.
int thresholdCode(const CompareArgs& args, const pipeline::ErrorStats& receivers) {
  int code = 0;
  if (args.max_rmse && receivers.rmse > *args.max_rmse) {
    std::fprintf(stderr, "penumbra compare: receivers RMSE %.6g is above --max-rmse %g\n",
                 receivers.rmse, *args.max_rmse);
    code = 1;
  }
  if (args.max_abs && receivers.max_abs > *args.max_abs) {
    std::fprintf(stderr, "penumbra compare: receivers max |dV| %.6g is above --max-abs %g\n",
                 receivers.max_abs, *args.max_abs);
    code = 1;
  }
  return code;
}

// The visibility buffers of a render or reference folder, light by light:
// V.exr (or V_reference.exr) for light 0, then V1.exr, V2.exr, ...
std::vector<std::string> lightFiles(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (int l = 0;; ++l) {
    const std::string base = dir + "/" + (l == 0 ? std::string("V") : "V" + std::to_string(l));
    if (std::filesystem::is_regular_file(base + ".exr", ec)) {
      files.push_back(base + ".exr");
    } else if (std::filesystem::is_regular_file(base + "_reference.exr", ec)) {
      files.push_back(base + "_reference.exr");
    } else {
      return files;
    }
  }
}

// One light's V and receiver mask (from a reference cache file's second
// channel, else every pixel).
void appendVisibility(const pipeline::ImageF& img, std::vector<float>& v,
                      std::vector<uint8_t>* mask) {
  const size_t n = static_cast<size_t>(img.width) * img.height;
  for (size_t i = 0; i < n; ++i) {
    v.push_back(img.pixels[i * img.channels]);
    if (mask != nullptr) mask->push_back(img.channels == 2 ? img.pixels[2 * i + 1] != 0.0f : 1);
  }
}

// A folder's lights, each checked to be a visibility buffer of w x h.
struct FolderLights {
  std::vector<std::string> files;
  std::vector<pipeline::ImageF> images;
};

FolderLights readFolder(const std::string& dir, size_t lights_wanted, const std::string& other) {
  FolderLights f;
  f.files = lightFiles(dir);
  if (f.files.empty()) throw InputError(dir + ": no V.exr (a render or reference folder)");
  if (lights_wanted != 0 && f.files.size() != lights_wanted) {
    throw InputError(other + " has " + std::to_string(lights_wanted) + " light(s), " + dir +
                     " has " + std::to_string(f.files.size()));
  }
  for (const std::string& file : f.files)
    f.images.push_back(pipeline::readImageF(file));
  return f;
}

// Two V files of different frames (scene, camera, light or size) are
// refused, when both say which frame they are (frame_id.hpp).
void checkSameFrame(const std::string& a_file, const std::string& b_file) {
  const std::string a = pipeline::readImageTag(a_file, pipeline::kFrameAttribute);
  const std::string b = pipeline::readImageTag(b_file, pipeline::kFrameAttribute);
  if (!a.empty() && !b.empty() && a != b) {
    throw InputError(a_file + ": frame " + a + " is not " + b_file + "'s frame " + b +
                     " (another scene, camera, light or size)");
  }
}

void checkSameSize(const pipeline::ImageF& a, const std::string& a_file, const pipeline::ImageF& b,
                   const std::string& b_file) {
  if (a.width != b.width || a.height != b.height || a.channels > 2) {
    throw InputError(a_file + ": not a visibility buffer of " + b_file + "'s size");
  }
}

// The signed difference a - b as a blue-white-red heat map over [-range, range].
void writeDifference(const std::string& path, const std::vector<float>& a,
                     const std::vector<float>& b, const std::vector<uint8_t>& mask, int w, int h) {
  pipeline::ImageF d{w, h, 1, std::vector<float>(a.size(), 0.0f)};
  for (size_t i = 0; i < a.size(); ++i)
    d.pixels[i] = mask[i] ? a[i] - b[i] : 0.0f;
  pipeline::writePng(path, pipeline::withScaleBar(pipeline::heatMap(d, 0, -0.25f, 0.25f, true),
                                                  pipeline::signedScale(0.25f)));
}

struct Pooled {
  std::vector<float> a, b, twin;
  std::vector<uint8_t> mask;
};

// Two folders, or three with the twin: every light, then all pooled.
// Every buffer is checked before anything is printed or written.
int compareFolders(const CompareArgs& args) {
  const FolderLights a = readFolder(args.a, 0, "");
  const FolderLights b = readFolder(args.b, a.files.size(), args.a);
  const bool split = !args.twin.empty();
  const FolderLights twin = split ? readFolder(args.twin, a.files.size(), args.a) : FolderLights{};
  for (size_t l = 0; l < a.files.size(); ++l) {
    checkSameSize(a.images[l], a.files[l], b.images[l], b.files[l]);
    checkSameFrame(a.files[l], b.files[l]);
    if (split) checkSameSize(twin.images[l], twin.files[l], b.images[l], b.files[l]);
    if (split) checkSameFrame(twin.files[l], b.files[l]);
  }
  if (!args.images_dir.empty()) std::filesystem::create_directories(args.images_dir);
  nlohmann::json out = {{"penumbra", pipeline::buildInfoJson()},
                        {"a", args.a},
                        {"b", args.b},
                        {"lights", nlohmann::json::array()}};
  if (split) out["twin"] = args.twin;
  Pooled all;
  for (size_t l = 0; l < a.files.size(); ++l) {
    std::vector<float> va, vb, vt;
    std::vector<uint8_t> mask;
    appendVisibility(a.images[l], va, nullptr);
    appendVisibility(b.images[l], vb, &mask);
    const pipeline::VisibilityMetrics m = pipeline::compareVisibility(va, vb, mask);
    nlohmann::json light = m.json();
    if (!args.json) {
      std::printf("light %zu: %s against %s\n", l, a.files[l].c_str(), b.files[l].c_str());
      printStats("receivers", m.receivers);
      printStats("penumbra", m.penumbra);
    }
    if (split) {
      appendVisibility(twin.images[l], vt, nullptr);
      const pipeline::VisibilityMetrics precision = pipeline::compareVisibility(va, vt, mask, vb);
      const pipeline::VisibilityMetrics algorithm = pipeline::compareVisibility(vt, vb, mask);
      light = {
          {"error", m.json()}, {"precision", precision.json()}, {"algorithm", algorithm.json()}};
      if (!args.json) {
        std::printf("  precision (against the twin %s, on the reference's penumbra):\n",
                    twin.files[l].c_str());
        printStats("penumbra", precision.penumbra);
        std::printf("  algorithm (the twin against the reference):\n");
        printStats("penumbra", algorithm.penumbra);
      }
    }
    if (!args.images_dir.empty()) {
      const int w = b.images[l].width, h = b.images[l].height;
      const std::string base = args.images_dir + "/light" + std::to_string(l) + "_";
      writeDifference(base + "error.png", va, vb, mask, w, h);
      if (split) {
        writeDifference(base + "precision.png", va, vt, mask, w, h);
        writeDifference(base + "algorithm.png", vt, vb, mask, w, h);
      }
    }
    out["lights"].push_back(light);
    all.a.insert(all.a.end(), va.begin(), va.end());
    all.b.insert(all.b.end(), vb.begin(), vb.end());
    all.twin.insert(all.twin.end(), vt.begin(), vt.end());
    all.mask.insert(all.mask.end(), mask.begin(), mask.end());
  }
  const pipeline::VisibilityMetrics pooled = pipeline::compareVisibility(all.a, all.b, all.mask);
  out["visibility"] = pooled.json();
  if (split) {
    out["precision"] = pipeline::compareVisibility(all.a, all.twin, all.mask, all.b).json();
    out["algorithm"] = pipeline::compareVisibility(all.twin, all.b, all.mask).json();
  }
  if (args.json) {
    std::printf("%s\n", out.dump(2).c_str());
    return thresholdCode(args, pooled.receivers);
  }
  std::printf("all %zu light(s), pooled:\n", a.files.size());
  printStats("receivers", pooled.receivers);
  printStats("penumbra", pooled.penumbra);
  if (split) {
    std::printf("  precision penumbra RMSE %.6f max %.6f; algorithm penumbra RMSE %.6f max %.6f\n",
                out["precision"]["penumbra"]["rmse"].get<double>(),
                out["precision"]["penumbra"]["max_abs"].get<double>(),
                out["algorithm"]["penumbra"]["rmse"].get<double>(),
                out["algorithm"]["penumbra"]["max_abs"].get<double>());
  }
  if (!args.images_dir.empty()) {
    std::printf("wrote the signed differences (blue -0.25 .. red +0.25) into %s\n",
                args.images_dir.c_str());
  }
  return thresholdCode(args, pooled.receivers);
}

}  // namespace

int runCompare(const CompareArgs& args) {
  std::error_code ec;
  if (std::filesystem::is_directory(args.a, ec) && std::filesystem::is_directory(args.b, ec))
    return compareFolders(args);
  if (!args.twin.empty()) throw InputError("--twin " + args.twin + ": needs A and B to be folders");
  const pipeline::ImageF a = pipeline::readImageF(args.a);
  const pipeline::ImageF b = pipeline::readImageF(args.b);
  if (a.width != b.width || a.height != b.height) {
    throw InputError(args.a + ": " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                     ", but " + args.b + " is " + std::to_string(b.width) + "x" +
                     std::to_string(b.height));
  }
  checkSameFrame(args.a, args.b);
  nlohmann::json out = {{"penumbra", pipeline::buildInfoJson()}, {"a", args.a}, {"b", args.b}};
  const size_t n = static_cast<size_t>(a.width) * a.height;
  int code = 0;
  if (a.channels <= 2 && b.channels <= 2) {
    // Visibility buffers; B's second channel (a reference's) is its receiver
    // mask, A's is ignored.
    std::vector<float> va(n), vb(n);
    std::vector<uint8_t> mask(n, 1);
    for (size_t i = 0; i < n; ++i) {
      va[i] = a.pixels[i * a.channels];
      vb[i] = b.pixels[i * b.channels];
      if (b.channels == 2) mask[i] = b.pixels[2 * i + 1] != 0.0f;
    }
    const pipeline::VisibilityMetrics m = pipeline::compareVisibility(va, vb, mask);
    out["visibility"] = m.json();
    if (!args.json) {
      printStats("receivers", m.receivers);
      printStats("penumbra", m.penumbra);
    }
    code = thresholdCode(args, m.receivers);
    if (!args.images_dir.empty()) {
      std::filesystem::create_directories(args.images_dir);
      writeDifference(args.images_dir + "/error.png", va, vb, mask, a.width, a.height);
    }
  } else {
    const pipeline::Image8 a8 = pipeline::readImage8(args.a), b8 = pipeline::readImage8(args.b);
    if (a8.channels != b8.channels) {
      throw InputError(args.a + ": " + std::to_string(a8.channels) + " channels, " + args.b +
                       " has " + std::to_string(b8.channels));
    }
    if (args.max_rmse || args.max_abs)
      throw InputError("--max-rmse and --max-abs judge visibility buffers, not 8-bit images");
    const double rmse = pipeline::rmse8(a8, b8);
    out["rmse_8bit"] = rmse;
    if (!args.json) std::printf("rmse %.4f (8-bit units)\n", rmse);
  }
  if (args.json) std::printf("%s\n", out.dump(2).c_str());
  return code;
}

}  // namespace cli
