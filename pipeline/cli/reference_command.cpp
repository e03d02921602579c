// penumbra reference SCENE: the Embree ground truth V of a scene's light
// (--light, 0 by default), cached (reference.hpp), written as
// OUT/V_reference.exr (light N > 0: VN_reference.exr, as render's VN.exr)
// and a heat map; and
// penumbra compare A B: the error metrics of image or buffer A against B;
// of two render or reference folders, every light's V and all pooled.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "pipeline/cli/commands.hpp"
#include "pipeline/cli/progress.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/input_error.hpp"

namespace cli {

using pipeline::InputError;

std::string defaultCacheDir() {
  if (const char* d = std::getenv("PENUMBRA_CACHE_DIR")) return d;
  if (const char* x = std::getenv("XDG_CACHE_HOME")) return std::string(x) + "/penumbra";
  if (const char* h = std::getenv("HOME")) return std::string(h) + "/.cache/penumbra";
  return "";
}

pipeline::Reference referenceFor(const pipeline::Scene& scene, int w, int h,
                                 const ReferenceArgs& args) {
  pipeline::ReferenceOptions o;
  o.samples = args.samples;
  o.seed = args.seed;
  o.primary_rays = args.primary;
  o.fixed_samples = args.fixed_samples;
  o.fast = args.fast;
  o.threads = args.threads;
  o.cache_dir = args.cache_dir;
  Progress progress("reference (" + std::to_string(args.samples) + " rays per pixel)", h,
                    args.quiet);
  o.progress = [&](int done, int total) {
    (void)total;
    progress.step("row " + std::to_string(done));
  };
  if (args.light < 0 || static_cast<size_t>(args.light) >= scene.lights.size())
    throw InputError("--light " + std::to_string(args.light) + ": the scene has " +
                     std::to_string(scene.lights.size()) + " light(s), 0 to " +
                     std::to_string(scene.lights.size() - 1));
  pipeline::Reference ref = pipeline::computeReference(scene, args.light, w, h, o);
  progress.done();
  return ref;
}

int runReference(const ReferenceArgs& args) {
  const pipeline::Scene scene = pipeline::loadScene(args.scene, args.frame);
  int w = scene.width, h = scene.height;
  if (!args.size.empty()) std::tie(w, h) = parseSize(args.size);
  const pipeline::Reference ref = referenceFor(scene, w, h, args);
  std::filesystem::create_directories(args.out_dir);
  const pipeline::ImageF v{w, h, 1, ref.visibility};
  const std::string name = args.light == 0 ? "V" : "V" + std::to_string(args.light);
  pipeline::writeExr(args.out_dir + "/" + name + "_reference.exr", v);
  pipeline::writePng(args.out_dir + "/" + name + "_reference_heat.png",
                     pipeline::heatMap(v, 0, 0.0f, 1.0f));
  if (!args.quiet) {
    std::printf("reference %s (%s): %dx%d, %d samples per pixel; wrote %s/%s_reference.exr\n",
                ref.key.c_str(), ref.from_cache ? "from the cache" : "computed", w, h, args.samples,
                args.out_dir.c_str(), name.c_str());
  }
  return 0;
}

namespace {

void printStats(const char* name, const pipeline::ErrorStats& s) {
  std::printf("%-10s %8zu px  rmse %.6f  mae %.6f  max %.6f  p99 %.6f  >1/255 %.4f  >1/32 %.4f\n",
              name, s.pixels, s.rmse, s.mae, s.max_abs, s.p99, s.over_1_255, s.over_1_32);
}

}  // namespace

namespace {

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

// Two folders: every light's V against the other folder's, then all of
// them pooled.
int compareFolders(const std::string& a_dir, const std::string& b_dir, bool json) {
  const std::vector<std::string> a = lightFiles(a_dir), b = lightFiles(b_dir);
  if (a.empty()) throw InputError(a_dir + ": no V.exr (a render or reference folder)");
  if (a.size() != b.size()) {
    throw InputError(a_dir + " has " + std::to_string(a.size()) + " light(s), " + b_dir + " has " +
                     std::to_string(b.size()));
  }
  nlohmann::json out = {{"a", a_dir}, {"b", b_dir}, {"lights", nlohmann::json::array()}};
  std::vector<float> all_a, all_b;
  std::vector<uint8_t> all_mask;
  for (size_t l = 0; l < a.size(); ++l) {
    const pipeline::ImageF ia = pipeline::readImageF(a[l]), ib = pipeline::readImageF(b[l]);
    if (ia.width != ib.width || ia.height != ib.height || ia.channels != 1) {
      throw InputError(a[l] + ": not a visibility buffer of " + b[l] + "'s size");
    }
    std::vector<float> va, vb;
    std::vector<uint8_t> mask;
    appendVisibility(ia, va, nullptr);
    appendVisibility(ib, vb, &mask);
    const pipeline::VisibilityMetrics m = pipeline::compareVisibility(va, vb, mask);
    out["lights"].push_back(m.json());
    if (!json) {
      std::printf("light %zu: %s against %s\n", l, a[l].c_str(), b[l].c_str());
      printStats("receivers", m.receivers);
      printStats("penumbra", m.penumbra);
    }
    all_a.insert(all_a.end(), va.begin(), va.end());
    all_b.insert(all_b.end(), vb.begin(), vb.end());
    all_mask.insert(all_mask.end(), mask.begin(), mask.end());
  }
  const pipeline::VisibilityMetrics pooled = pipeline::compareVisibility(all_a, all_b, all_mask);
  out["visibility"] = pooled.json();
  if (json) {
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("all %zu light(s), pooled:\n", a.size());
    printStats("receivers", pooled.receivers);
    printStats("penumbra", pooled.penumbra);
  }
  return 0;
}

}  // namespace

int runCompare(const std::string& a_path, const std::string& b_path, bool json) {
  std::error_code ec;
  if (std::filesystem::is_directory(a_path, ec) && std::filesystem::is_directory(b_path, ec))
    return compareFolders(a_path, b_path, json);
  const pipeline::ImageF a = pipeline::readImageF(a_path);
  const pipeline::ImageF b = pipeline::readImageF(b_path);
  if (a.width != b.width || a.height != b.height) {
    throw InputError(a_path + ": " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                     ", but " + b_path + " is " + std::to_string(b.width) + "x" +
                     std::to_string(b.height));
  }
  nlohmann::json out = {{"a", a_path}, {"b", b_path}};
  const size_t n = static_cast<size_t>(a.width) * a.height;
  if (a.channels == 1 && (b.channels == 1 || b.channels == 2)) {
    // Visibility buffers; a reference cache file carries the receiver mask.
    std::vector<float> va(n), vb(n);
    std::vector<uint8_t> mask(n, 1);
    for (size_t i = 0; i < n; ++i) {
      va[i] = a.pixels[i];
      vb[i] = b.pixels[i * b.channels];
      if (b.channels == 2) mask[i] = b.pixels[2 * i + 1] != 0.0f;
    }
    const pipeline::VisibilityMetrics m = pipeline::compareVisibility(va, vb, mask);
    out["visibility"] = m.json();
    if (!json) {
      printStats("receivers", m.receivers);
      printStats("penumbra", m.penumbra);
    }
  } else {
    const pipeline::Image8 a8 = pipeline::readImage8(a_path), b8 = pipeline::readImage8(b_path);
    if (a8.channels != b8.channels) {
      throw InputError(a_path + ": " + std::to_string(a8.channels) + " channels, " + b_path +
                       " has " + std::to_string(b8.channels));
    }
    const double rmse = pipeline::rmse8(a8, b8);
    out["rmse_8bit"] = rmse;
    if (!json) std::printf("rmse %.4f (8-bit units)\n", rmse);
  }
  if (json) std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

}  // namespace cli
