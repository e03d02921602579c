// penumbra reference SCENE: the Embree ground truth V of a scene's light
// (--light, 0 by default), cached (reference.hpp), written as
// OUT/V_reference.exr (light N > 0: VN_reference.exr, as render's VN.exr;
// channel 0 V, channel 1 the receiver mask) and a heat map.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "pipeline/cli/commands.hpp"
#include "pipeline/cli/progress.hpp"
#include "pipeline/frame/frame_id.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/heat_legend.hpp"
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
  pipeline::writeExr(args.out_dir + "/" + name + "_reference.exr", pipeline::visibilityAndMask(ref),
                     {{pipeline::kFrameAttribute, pipeline::frameId(scene, args.light, w, h)}});
  pipeline::writePng(
      args.out_dir + "/" + name + "_reference_heat.png",
      pipeline::withScaleBar(pipeline::heatMap(v, 0, 0.0f, 1.0f), pipeline::unitScale()));
  if (!args.quiet) {
    std::printf("reference %s (%s): %dx%d, %d samples per pixel; wrote %s/%s_reference.exr\n",
                ref.key.c_str(), ref.from_cache ? "from the cache" : "computed", w, h, args.samples,
                args.out_dir.c_str(), name.c_str());
  }
  return 0;
}

}  // namespace cli
