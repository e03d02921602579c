// penumbra: the command-line program. Subcommands render, demo, list, info,
// golden check / update (commands.hpp). Exit codes: 0 success, 1 a failure while running, 2 bad
// usage or bad input, with one line on stderr saying what and where.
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "penumbra: a bit-exact software GPU for the shading passes of soft-shadow "
      "algorithms"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("penumbra ") + pipeline::penumbraVersion() + " (" +
                                        pipeline::penumbraCommit() + ")");
  cli::RenderArgs render;
  CLI::App* r = app.add_subcommand("render", "render a scene with one technique");
  r->add_option("scene", render.scene, "scene file (.json)")->required();
  r->add_option("--technique,-t", render.technique, "technique id (penumbra list)")
      ->capture_default_str();
  r->add_option("--set", render.sets, "technique parameter name=value (repeatable)");
  r->add_option("--dump-passes", render.dump_dir, "write every pass's buffers to this folder")
      ->check(kOutputFolder);
  r->add_option("--trace-pixel", render.trace_pixel, "record the history of pixel X,Y");
  r->add_option("--precision", render.precision,
                "the device's precision model: reference (default), d3d11 or llvmpipe");
  r->add_option("--integer-overflow", render.integer_overflow,
                "integer targets past their range: saturate (the models' default) or wrap");
  r->add_option("--frame", render.frame,
                "animation frame: which image of each emission sequence (replaces the scene's "
                "\"frame\")")
      ->check(CLI::NonNegativeNumber);
  addCommon(r, render.common);

  cli::CommonOptions demo;
  CLI::App* d = app.add_subcommand("demo", "render the default scene with every technique");
  addCommon(d, demo);

  CLI::App* l = app.add_subcommand("list", "list techniques and their parameters");
  std::string info_scene;
  std::optional<int> info_frame;
  CLI::App* i = app.add_subcommand("info", "print what a scene contains");
  i->add_option("scene", info_scene, "scene file (.json)")->required();
  i->add_option("--frame", info_frame, "animation frame")->check(CLI::NonNegativeNumber);

  cli::ReferenceArgs ref;
  ref.cache_dir = cli::defaultCacheDir();
  CLI::App* rf = app.add_subcommand("reference", "the Embree ground truth V of a scene");
  rf->add_option("scene", ref.scene, "scene file (.json)")->required();
  rf->add_option("--samples", ref.samples, "rays per pixel (a perfect square)")
      ->capture_default_str();
  rf->add_option("--seed", ref.seed, "sample seed")->capture_default_str();
  rf->add_option("--size", ref.size, "image size WxH (default: the scene's)");
  rf->add_option("--light", ref.light,
                 "which light (an RGB emission is one light per channel: `penumbra info`)")
      ->capture_default_str();
  rf->add_flag("--fixed-samples", ref.fixed_samples,
               "the same light points for every pixel (accum's samples, for same-sample "
               "comparisons)");
  rf->add_option("--frame", ref.frame, "animation frame (replaces the scene's \"frame\")")
      ->check(CLI::NonNegativeNumber);
  rf->add_flag("--primary", ref.primary, "surface points from camera rays, not the depth buffer");
  rf->add_flag(
      "--fast", ref.fast,
      "native ISA and 16-ray packets: the same rays, not bit-pinned (for timing, not goldens)");
  rf->add_option("--cache", ref.cache_dir, "cache folder (\"\" = none)")->capture_default_str();
  rf->add_option("--out", ref.out_dir, "output folder")
      ->capture_default_str()
      ->check(kOutputFolder);
  rf->add_option("--threads", ref.threads, "worker threads, 0 = all")->check(CLI::Range(0, 1024));
  rf->add_flag("--quiet,-q", ref.quiet, "print nothing but errors");

  cli::CompareArgs compare;
  CLI::App* cmp = app.add_subcommand("compare", "error metrics of image or buffer A against B");
  cmp->add_option("a", compare.a,
                  "image or buffer (.png, .exr), or a render folder: every light's V")
      ->required();
  cmp->add_option("b", compare.b, "the reference (.png, .exr, or a render or reference folder)")
      ->required();
  cmp->add_option("--twin", compare.twin,
                  "the same technique's arithmetic=exact render folder: split A's error into "
                  "precision (A against it) and algorithm (it against B)");
  cmp->add_option("--images", compare.images_dir,
                  "write each light's signed differences as heat maps into this folder")
      ->check(kOutputFolder);
  cmp->add_option("--max-rmse", compare.max_rmse,
                  "exit 1 when the receivers' RMSE (pooled over the lights) is above this")
      ->check(CLI::NonNegativeNumber);
  cmp->add_option("--max-abs", compare.max_abs,
                  "exit 1 when the receivers' largest |dV| is above this")
      ->check(CLI::NonNegativeNumber);
  cmp->add_flag("--json", compare.json, "print the metrics as JSON");

  cli::BenchArgs bench;
  bench.cache_dir = cli::defaultCacheDir();
  CLI::App* b = app.add_subcommand("bench", "run time against error for a sweep of configurations");
  b->add_option("sweep", bench.sweep, "sweep file (.json), e.g. bench/sweep_default.json");
  b->add_flag("--quick", bench.quick, "the built-in quick sweep (default scene, 128x128)");
  b->add_option("--shard", bench.shard, "run the i-th of n disjoint slices: i/n");
  b->add_option("--merge", bench.merge, "combine these results.json files instead of running");
  b->add_option("--out", bench.out_dir, "output folder")
      ->capture_default_str()
      ->check(kOutputFolder);
  b->add_option("--cache", bench.cache_dir, "reference cache folder")->capture_default_str();
  b->add_option("--threads", bench.threads, "worker threads, 0 = all (default: the sweep's)");
  b->add_flag("--quiet,-q", bench.quiet, "print nothing but errors");

  CLI::App* g = app.add_subcommand("golden", "check or update golden images");
  g->require_subcommand(1);
  cli::GoldenArgs check_args, update_args;
  CLI::App* gc = g->add_subcommand("check", "render every golden case and compare to the bit");
  gc->add_option("dir", check_args.dir, "golden folder (with manifest.json)")->required();
  gc->add_option("--only", check_args.only, "only these cases (repeatable)");
  gc->add_option("--threads", check_args.threads, "worker threads, 0 = all")
      ->check(CLI::Range(0, 1024));
  gc->add_option("--report", check_args.report_dir,
                 "where actual/expected/diff/heat images of mismatches go")
      ->capture_default_str()
      ->check(kOutputFolder);
  gc->add_flag("--quiet,-q", check_args.quiet, "print only mismatches");
  gc->add_flag("--json", check_args.json, "print the report as JSON (every case, its status)");
  gc->add_option("--junit", check_args.junit,
                 "also write the report as JUnit XML to this file (for CI test views)");
  CLI::App* gu = g->add_subcommand("update", "rewrite the named golden cases");
  gu->add_option("dir", update_args.dir, "golden folder (with manifest.json)")->required();
  gu->add_option("--only", update_args.only, "cases to rewrite (repeatable)");
  gu->add_flag("--all", update_args.all, "rewrite every case");
  gu->add_flag("--force", update_args.force, "update even when CI=true");
  gu->add_option("--threads", update_args.threads, "worker threads, 0 = all")
      ->check(CLI::Range(0, 1024));
  gu->add_flag("--quiet,-q", update_args.quiet, "print only changes");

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
    // CLI11 validates only values given; the defaults ("out", ...) too.
    auto folder = [](const std::string& option, const std::string& path) {
      std::string p = path;
      const std::string why = kOutputFolder(p);
      if (!why.empty()) throw pipeline::InputError(option + " " + why);
    };
    if (r->parsed()) folder("--out", render.common.out_dir);
    if (d->parsed()) folder("--out", demo.out_dir);
    if (rf->parsed()) folder("--out", ref.out_dir);
    if (b->parsed()) folder("--out", bench.out_dir);
    if (gc->parsed()) folder("--report", check_args.report_dir);
    if (r->parsed()) return cli::runRender(render);
    if (d->parsed()) return cli::runDemo(demo);
    if (l->parsed()) return cli::runList();
    if (i->parsed()) return cli::runInfo(info_scene, info_frame);
    if (rf->parsed()) return cli::runReference(ref);
    if (b->parsed()) return cli::runBench(bench);
    if (cmp->parsed()) return cli::runCompare(compare);
    if (gc->parsed()) return cli::runGoldenCheck(check_args);
    if (gu->parsed()) return cli::runGoldenUpdate(update_args);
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
  return 1;
}
