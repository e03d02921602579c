// penumbra: the command-line program. Subcommands render, demo, list, info,
// golden check / update (commands.hpp). Exit codes: 0 success, 1 a failure while running, 2 bad
// usage or bad input, with one line on stderr saying what and where.
#include <malloc.h>

#include <cstdio>
#include <exception>
#include <filesystem>

#include <CLI/CLI.hpp>

#include "pipeline/cli/commands.hpp"
#include "pipeline/frame/build_info.hpp"
#include "pipeline/scene/input_error.hpp"
#include "raster/error.hpp"

namespace {

// An output folder that exists as a file is refused before any work (exit 2).
const CLI::Validator kOutputFolder(
    [](std::string& path) {
      std::error_code ec;
      if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec))
        return path + " exists and is not a folder";
      return std::string();
    },
    "FOLDER");

void addCommon(CLI::App* app, cli::CommonOptions& o) {
  app->add_option("--out", o.out_dir, "output folder (created)")
      ->capture_default_str()
      ->check(kOutputFolder);
  app->add_option("--size", o.size, "image size WxH (default: the scene's)");
  app->add_option("--threads", o.threads, "worker threads, 0 = all")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app->add_flag("--quiet,-q", o.quiet, "print nothing but errors");
}

// Every subcommand's arguments and the CLI11 app that fills them.
struct Subcommands {
  cli::RenderArgs render;
  cli::CommonOptions demo;
  std::string info_scene;
  std::optional<int> info_frame;
  bool list_json = false, info_json = false;
  cli::ReferenceArgs ref;
  cli::CompareArgs compare;
  cli::BenchArgs bench;
  cli::StressArgs stress;
  cli::GoldenArgs check, update, prune, merge;
  CLI::App *render_app = nullptr, *demo_app = nullptr, *list_app = nullptr, *info_app = nullptr,
           *ref_app = nullptr, *compare_app = nullptr, *bench_app = nullptr, *stress_app = nullptr,
           *check_app = nullptr, *update_app = nullptr, *prune_app = nullptr, *merge_app = nullptr;
};

void declareRender(CLI::App& app, Subcommands& c) {
  c.render_app = app.add_subcommand("render", "render a scene with one technique");
  c.render_app->add_option("scene", c.render.scene, "scene file (.json)")->required();
  c.render_app->add_option("--technique,-t", c.render.technique, "technique id (penumbra list)")
      ->capture_default_str();
  c.render_app->add_option("--set", c.render.sets, "technique parameter name=value (repeatable)");
  c.render_app
      ->add_option("--dump-passes", c.render.dump_dir, "write every pass's buffers to this folder")
      ->check(kOutputFolder);
  c.render_app->add_option("--trace-pixel", c.render.trace_pixel,
                           "record the history of pixel X,Y");
  c.render_app->add_option("--precision", c.render.precision,
                           "the device's precision model: reference (default), d3d11 or llvmpipe");
  c.render_app->add_option(
      "--integer-overflow", c.render.integer_overflow,
      "integer targets past their range: saturate (the models' default) or wrap");
  c.render_app
      ->add_option("--frame", c.render.frame,
                   "animation frame: which image of each emission sequence (replaces the scene's "
                   "\"frame\")")
      ->check(CLI::NonNegativeNumber);
  c.render_app
      ->add_option("--repeat", c.render.repeat,
                   "render the frame N times in this process; stats.json gains every frame's "
                   "and every pass's seconds (the first is the cold one)")
      ->check(CLI::Range(1, 1000));
  addCommon(c.render_app, c.render.common);
}

void declareSceneCommands(CLI::App& app, Subcommands& c) {
  c.demo_app = app.add_subcommand("demo", "render the default scene with every technique");
  addCommon(c.demo_app, c.demo);

  c.list_app = app.add_subcommand("list", "list techniques and their parameters");
  c.list_app->add_flag("--json", c.list_json, "print them as JSON");
  c.info_app = app.add_subcommand("info", "print what a scene contains");
  c.info_app->add_option("scene", c.info_scene, "scene file (.json)")->required();
  c.info_app->add_option("--frame", c.info_frame, "animation frame")->check(CLI::NonNegativeNumber);
  c.info_app->add_flag("--json", c.info_json, "print it as JSON");
}

void declareReference(CLI::App& app, Subcommands& c) {
  c.ref.cache_dir = cli::defaultCacheDir();
  c.ref_app = app.add_subcommand("reference", "the Embree ground truth V of a scene");
  c.ref_app->add_option("scene", c.ref.scene, "scene file (.json)")->required();
  c.ref_app->add_option("--samples", c.ref.samples, "rays per pixel (a perfect square)")
      ->capture_default_str();
  c.ref_app->add_option("--seed", c.ref.seed, "sample seed")->capture_default_str();
  c.ref_app->add_option("--size", c.ref.size, "image size WxH (default: the scene's)");
  c.ref_app
      ->add_option("--light", c.ref.light,
                   "which light (an RGB emission is one light per channel: `penumbra info`)")
      ->capture_default_str();
  c.ref_app->add_flag("--fixed-samples", c.ref.fixed_samples,
                      "the same light points for every pixel (accum's samples, for same-sample "
                      "comparisons)");
  c.ref_app->add_option("--frame", c.ref.frame, "animation frame (replaces the scene's \"frame\")")
      ->check(CLI::NonNegativeNumber);
  c.ref_app->add_flag("--primary", c.ref.primary,
                      "surface points from camera rays, not the depth buffer");
  c.ref_app->add_flag(
      "--fast", c.ref.fast,
      "native ISA and 16-ray packets: the same rays, not bit-pinned (for timing, not goldens)");
  c.ref_app->add_option("--cache", c.ref.cache_dir, "cache folder (\"\" = none)")
      ->capture_default_str();
  c.ref_app->add_option("--out", c.ref.out_dir, "output folder")
      ->capture_default_str()
      ->check(kOutputFolder);
  c.ref_app->add_option("--threads", c.ref.threads, "worker threads, 0 = all")
      ->check(CLI::Range(0, 1024));
  c.ref_app->add_flag("--quiet,-q", c.ref.quiet, "print nothing but errors");
}

void declareCompare(CLI::App& app, Subcommands& c) {
  c.compare_app = app.add_subcommand("compare", "error metrics of image or buffer A against B");
  c.compare_app
      ->add_option("a", c.compare.a,
                   "image or buffer (.png, .exr), or a render folder: every light's V")
      ->required();
  c.compare_app
      ->add_option("b", c.compare.b, "the reference (.png, .exr, or a render or reference folder)")
      ->required();
  c.compare_app->add_option(
      "--twin", c.compare.twin,
      "the same technique's arithmetic=exact render folder: split A's error into "
      "precision (A against it) and algorithm (it against B)");
  c.compare_app
      ->add_option("--images", c.compare.images_dir,
                   "write each light's signed differences as heat maps into this folder")
      ->check(kOutputFolder);
  c.compare_app
      ->add_option("--max-rmse", c.compare.max_rmse,
                   "exit 1 when the receivers' RMSE (pooled over the lights) is above this")
      ->check(CLI::NonNegativeNumber);
  c.compare_app
      ->add_option("--max-abs", c.compare.max_abs,
                   "exit 1 when the receivers' largest |dV| is above this")
      ->check(CLI::NonNegativeNumber);
  c.compare_app->add_flag("--json", c.compare.json, "print the metrics as JSON");
}

void declareBench(CLI::App& app, Subcommands& c) {
  c.bench.cache_dir = cli::defaultCacheDir();
  c.bench_app = app.add_subcommand("bench", "run time against error for a sweep of configurations");
  c.bench_app->add_option("sweep", c.bench.sweep,
                          "sweep file (.json), e.g. bench/sweep_default.json");
  c.bench_app->add_flag("--quick", c.bench.quick,
                        "the built-in quick sweep (default scene, 128x128)");
  c.bench_app->add_option("--shard", c.bench.shard, "run the i-th of n disjoint slices: i/n");
  c.bench_app->add_option("--merge", c.bench.merge,
                          "combine these results.json files instead of running");
  c.bench_app->add_option("--out", c.bench.out_dir, "output folder")
      ->capture_default_str()
      ->check(kOutputFolder);
  c.bench_app->add_option("--cache", c.bench.cache_dir, "reference cache folder")
      ->capture_default_str();
  c.bench_app->add_option("--threads", c.bench.threads,
                          "worker threads, 0 = all (default: the sweep's)");
  c.bench_app->add_flag("--quiet,-q", c.bench.quiet, "print nothing but errors");
}

void declareStress(CLI::App& app, Subcommands& c) {
  c.stress.cache_dir = cli::defaultCacheDir();
  c.stress_app = app.add_subcommand(
      "stress",
      "adversarial scenes through every technique: invariants checked, errors classified");
  c.stress_app->add_flag("--quick", c.stress.quick,
                         "the suite's smoke run: the quick cases, defaults and twins, 48x48");
  c.stress_app->add_option("--only", c.stress.only, "only this case (repeatable)");
  c.stress_app->add_flag("--curves", c.stress.curves,
                         "the stability curves: the plate case scaled 1e-3 to 1e6 and moved 0 to "
                         "1e7 (64x64; --quick: 3 points an axis at 32x32)");
  c.stress_app->add_option("--technique,-t", c.stress.techniques,
                           "only this technique's configurations (repeatable)");
  c.stress_app->add_option("--size", c.stress.size, "frames are N x N (default 128, --quick 48)")
      ->check(CLI::Range(8, 2048));
  c.stress_app
      ->add_option("--samples", c.stress.samples,
                   "the reference's light samples, a perfect square (default 256, --quick 64)")
      ->check(CLI::Range(1, 65536));
  c.stress_app->add_option("--out", c.stress.out_dir, "output folder")
      ->capture_default_str()
      ->check(kOutputFolder);
  c.stress_app->add_option("--cache", c.stress.cache_dir, "reference cache folder")
      ->capture_default_str();
  c.stress_app->add_option("--threads", c.stress.threads, "worker threads, 0 = all")
      ->check(CLI::Range(0, 1024));
  c.stress_app->add_flag("--quiet,-q", c.stress.quiet, "print nothing but bugs and errors");
}

void declareGolden(CLI::App& app, Subcommands& c) {
  CLI::App* g = app.add_subcommand("golden", "check or update golden images");
  g->require_subcommand(1);
  c.check_app = g->add_subcommand("check", "render every golden case and compare to the bit");
  c.check_app->add_option("dir", c.check.dir, "golden folder (with manifest.json)")->required();
  c.check_app->add_option("--only", c.check.only, "only these cases (repeatable)");
  c.check_app->add_option("--threads", c.check.threads, "worker threads, 0 = all")
      ->check(CLI::Range(0, 1024));
  c.check_app
      ->add_option("--report", c.check.report_dir,
                   "where actual/expected/diff/heat images of mismatches go")
      ->capture_default_str()
      ->check(kOutputFolder);
  c.check_app->add_flag("--quiet,-q", c.check.quiet, "print only mismatches");
  c.check_app->add_flag("--json", c.check.json,
                        "print the report as JSON (every case, its status)");
  c.check_app->add_option("--junit", c.check.junit,
                          "also write the report as JUnit XML to this file (for CI test views)");
  c.check_app->add_option("--shard", c.check.shard,
                          "check the i-th of n disjoint slices of the cases: i/n, 0 <= i < n "
                          "(the cases whose manifest index % n == i); golden merge joins them");
  c.merge_app = g->add_subcommand("merge", "join the --json reports of golden check's shards");
  c.merge_app->add_option("reports", c.merge.reports, "golden check --json outputs")->required();
  c.merge_app->add_flag("--json", c.merge.json, "print the joined report as JSON");
  c.merge_app->add_option("--junit", c.merge.junit, "also write it as JUnit XML to this file");
  c.merge_app->add_flag("--quiet,-q", c.merge.quiet, "print only failures");
  c.update_app = g->add_subcommand("update", "rewrite the named golden cases");
  c.update_app->add_option("dir", c.update.dir, "golden folder (with manifest.json)")->required();
  c.update_app->add_option("--only", c.update.only, "cases to rewrite (repeatable)");
  c.update_app->add_flag("--all", c.update.all, "rewrite every case");
  c.update_app->add_flag("--force", c.update.force, "update even when CI=true");
  c.update_app->add_option("--threads", c.update.threads, "worker threads, 0 = all")
      ->check(CLI::Range(0, 1024));
  c.update_app->add_flag("--quiet,-q", c.update.quiet, "print only changes");
  c.prune_app = g->add_subcommand("prune", "remove the goldens no manifest case names");
  c.prune_app->add_option("dir", c.prune.dir, "golden folder (with manifest.json)")->required();
  c.prune_app->add_flag("--force", c.prune.force, "prune even when CI=true");
  c.prune_app->add_flag("--quiet,-q", c.prune.quiet, "print nothing but errors");
}

// CLI11 validates only values given: the default output folders ("out", ...) too.
void checkDefaultFolders(const Subcommands& c) {
  auto folder = [](const std::string& option, const std::string& path) {
    std::string p = path;
    const std::string why = kOutputFolder(p);
    if (!why.empty()) throw pipeline::InputError(option + " " + why);
  };
  if (c.render_app->parsed()) folder("--out", c.render.common.out_dir);
  if (c.demo_app->parsed()) folder("--out", c.demo.out_dir);
  if (c.ref_app->parsed()) folder("--out", c.ref.out_dir);
  if (c.bench_app->parsed()) folder("--out", c.bench.out_dir);
  if (c.stress_app->parsed()) folder("--out", c.stress.out_dir);
  if (c.check_app->parsed()) folder("--report", c.check.report_dir);
}

int dispatch(const Subcommands& c) {
  if (c.render_app->parsed()) return cli::runRender(c.render);
  if (c.demo_app->parsed()) return cli::runDemo(c.demo);
  if (c.list_app->parsed()) return cli::runList(c.list_json);
  if (c.info_app->parsed()) return cli::runInfo(c.info_scene, c.info_frame, c.info_json);
  if (c.ref_app->parsed()) return cli::runReference(c.ref);
  if (c.bench_app->parsed()) return cli::runBench(c.bench);
  if (c.stress_app->parsed()) return cli::runStress(c.stress);
  if (c.compare_app->parsed()) return cli::runCompare(c.compare);
  if (c.check_app->parsed()) return cli::runGoldenCheck(c.check);
  if (c.update_app->parsed()) return cli::runGoldenUpdate(c.update);
  if (c.prune_app->parsed()) return cli::runGoldenPrune(c.prune);
  if (c.merge_app->parsed()) return cli::runGoldenMerge(c.merge);
  return 1;
}

// The program; main() only keeps an exception out of the runtime.
int run(int argc, char** argv) {
  CLI::App app{
      "penumbra: a bit-exact software GPU for the shading passes of soft-shadow "
      "algorithms"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("penumbra ") + pipeline::penumbraVersion() + " (" +
                                        pipeline::penumbraCommit() + ")");
  Subcommands c;
  declareRender(app, c);
  declareSceneCommands(app, c);
  declareReference(app, c);
  declareCompare(app, c);
  declareBench(app, c);
  declareStress(app, c);
  declareGolden(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "penumbra: %s (see penumbra --help)\n", e.what());
    return 2;
  }
  try {
    checkDefaultFolders(c);
    return dispatch(c);
  } catch (const pipeline::InputError& e) {
    std::fprintf(stderr, "penumbra: %s\n", e.what());
    return 2;
  } catch (const raster::InvalidArgument& e) {
    std::fprintf(stderr, "penumbra: %s\n", e.what());
    return 1;  // the program built an invalid draw: a failure while running, not bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "penumbra: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Frames allocate and free buffers of hundreds of kilobytes and more
  // (setup arrays, bins, the techniques' tables; surfaces of 1 MiB and more
  // have raster's plane pool, plane_memory.hpp). glibc serves large ones
  // from mmap and gives them back on free, so every frame faults its pages
  // in again; kept in the heap they are reused warm. Invisible in every output.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  try {
    return run(argc, argv);
  } catch (...) {  // not a std::exception (run() handles those): nothing to say what
    std::fprintf(stderr, "penumbra: unexpected error\n");
    return 1;
  }
}
