// The subcommands of `penumbra` (main.cpp parses the command line with CLI11
// and maps failures to exit codes: 0 success, 1 a failure while running,
// 2 bad usage or bad input). Each command validates all of its input before
// it writes anything.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cli {

struct CommonOptions {
  std::string out_dir = "out";
  std::string size;  // "WxH", empty = the scene's
  int threads = 0;
  bool quiet = false;
};

struct RenderArgs {
  CommonOptions common;
  std::string scene;
  std::string technique = "hard-sv";
  std::vector<std::string> sets;  // name=value or technique.name=value
  std::string dump_dir;
  std::string trace_pixel;       // "x,y"
  std::string precision;         // a preset model's name, "" = the reference model
  std::string integer_overflow;  // "saturate" or "wrap", "" = the model's
  std::optional<int> frame;      // --frame: replaces the scene's
  int repeat = 1;                // --repeat: frames rendered in this process (cold, then warm)
};

struct GoldenArgs {
  std::string dir;
  std::vector<std::string> only;
  bool all = false, force = false, quiet = false;
  int threads = 0;
  std::string report_dir = "golden-report";
  bool json = false;                 // check: the report as JSON on stdout instead of lines
  std::string junit;                 // check: also write the report as JUnit XML here
  std::string shard;                 // check: "i/n", the cases whose manifest index % n == i
  std::vector<std::string> reports;  // merge: check --json outputs, one per shard
};

struct ReferenceArgs {
  std::string scene, size, out_dir = "out", cache_dir;
  int samples = 1024, threads = 0, light = 0;
  uint64_t seed = 1;
  bool primary = false, fixed_samples = false, fast = false, quiet = false;
  std::optional<int> frame;
};

struct BenchArgs {
  std::string sweep, out_dir = "out/bench", cache_dir, shard;
  std::vector<std::string> merge;  // results.json files to combine
  int threads = -1;                // -1: the sweep file's
  bool quick = false, quiet = false;
};

struct StressArgs {
  std::string out_dir = "out/stress", cache_dir;
  std::vector<std::string> only, techniques;
  int size = 0, samples = 0;  // 0: 48 and 64 with --quick, else 128 and 256
  int threads = 0;
  bool quick = false, quiet = false;
  bool curves = false;  // the stability curves instead of the cases
};

int runRender(const RenderArgs& args);
int runStress(const StressArgs& args);
int runBench(const BenchArgs& args);
int runReference(const ReferenceArgs& args);
struct CompareArgs {
  std::string a, b;
  std::string twin;        // --twin: the exact twin's render folder (split the error)
  std::string images_dir;  // --images: where the signed difference maps go
  std::optional<double> max_rmse, max_abs;  // thresholds on the receivers: exit 1 past them
  bool json = false;
};
int runCompare(const CompareArgs& args);
std::string defaultCacheDir();
int runGoldenCheck(const GoldenArgs& args);
int runGoldenUpdate(const GoldenArgs& args);
int runGoldenPrune(const GoldenArgs& args);
int runGoldenMerge(const GoldenArgs& args);
// "i/n" with 0 <= i < n (bench and golden check's --shard).
std::pair<int, int> parseShard(const std::string& text);
int runDemo(const CommonOptions& options);
int runList(bool json);
int runInfo(const std::string& scene, std::optional<int> frame, bool json);

// "WxH" -> (w, h) in [1, kMaxSceneSize]; InputError otherwise.
std::pair<int, int> parseSize(const std::string& text);

}  // namespace cli
