// penumbra bench SWEEP: run time against error for every configuration of a
// sweep file — scenes x sizes x technique configurations — in one table.
// Per scene and size the Embree reference is computed once (cached); per
// configuration, `warmup` untimed renders, then `runs` timed ones: the
// median wall time in total and per pass; the error metrics of V against the
// reference (receivers and penumbra), and the deterministic counters and
// buffer memory of the last run. Writes OUT/bench.json and OUT/bench.md.
//
// Sweep file: {"scenes": ["../data/scenes/default.json", ...] (relative to
// the sweep file), "sizes": [[512, 512]], "runs": 5, "warmup": 1,
// "reference_samples": 1024, "threads": 0,
// "configs": [{"technique": "pcf", "set": {"kernel": "3"}}, ...]}
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pipeline/atomic_file.hpp"
#include "pipeline/buffer_images.hpp"
#include "pipeline/cli/commands.hpp"
#include "pipeline/cli/progress.hpp"
#include "pipeline/input_error.hpp"
#include "pipeline/json_reader.hpp"
#include "pipeline/metrics.hpp"
#include "pipeline/reference.hpp"
#include "pipeline/render.hpp"

namespace cli {

using pipeline::InputError;

namespace {

struct Config {
  std::string technique;
  std::map<std::string, std::string> set;
  std::string label() const {
    std::string s = technique;
    for (const auto& [k, v] : set)
      s += " " + k + "=" + v;
    return s;
  }
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int runBench(const BenchArgs& args) {
  std::ifstream in(args.sweep, std::ios::binary);
  if (!in) throw InputError(args.sweep + ": no such sweep file");
  std::ostringstream text;
  text << in.rdbuf();
  const nlohmann::json doc = pipeline::parseJson(text.str(), args.sweep);
  const pipeline::JsonReader root(doc, args.sweep);
  root.keys({"description", "scenes", "sizes", "runs", "warmup", "reference_samples", "threads",
             "configs"});
  const std::string base = std::filesystem::path(args.sweep).parent_path().string();
  std::vector<pipeline::Scene> scenes;
  const pipeline::JsonReader sj = root["scenes"];
  for (size_t i = 0; i < sj.size(); ++i)
    scenes.push_back(pipeline::loadScene((std::filesystem::path(base) / sj[i].string()).string()));
  std::vector<std::pair<int, int>> sizes;
  const pipeline::JsonReader zj = root["sizes"];
  for (size_t i = 0; i < zj.size(); ++i) {
    if (zj[i].size() != 2) zj[i].fail("expected [width, height]");
    sizes.emplace_back(zj[i][0].integer(1, pipeline::kMaxSceneSize),
                       zj[i][1].integer(1, pipeline::kMaxSceneSize));
  }
  const int runs = root.has("runs") ? root["runs"].integer(1, 1000) : 5;
  const int warmup = root.has("warmup") ? root["warmup"].integer(0, 100) : 1;
  const int samples = root.has("reference_samples") ? root["reference_samples"].integer(1, 65536) : 1024;
  const int threads = args.threads >= 0 ? args.threads
                                        : (root.has("threads") ? root["threads"].integer(0, 1024) : 0);
  std::vector<Config> configs;
  const pipeline::JsonReader cj = root["configs"];
  for (size_t i = 0; i < cj.size(); ++i) {
    cj[i].keys({"technique", "set"});
    Config c{cj[i]["technique"].string(), {}};
    if (cj[i].has("set")) {
      const pipeline::JsonReader set = cj[i]["set"];
      set.expectObject();
      for (const auto& [k, v] : set.value().items())
        c.set[k] = v.is_string() ? v.get<std::string>() : v.dump();
    }
    configs.push_back(c);
  }
  // Validate every configuration before the long work starts.
  for (const pipeline::Scene& s : scenes) {
    for (const Config& c : configs) {
      pipeline::RenderOptions o;
      o.technique = c.technique;
      o.overrides = c.set;
      o.width = o.height = 8;
      pipeline::render(s, o);
    }
  }

  nlohmann::json results = nlohmann::json::array();
  std::ostringstream md;
  md << "| scene | size | configuration | median ms | penumbra RMSE | penumbra max | receivers RMSE"
        " | > 1/32 | fragments shaded | buffer MB |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  Progress progress("bench", static_cast<int>(scenes.size() * sizes.size() * configs.size()),
                    args.quiet);
  for (const pipeline::Scene& scene : scenes) {
    for (const auto& [w, h] : sizes) {
      pipeline::ReferenceOptions ro;
      ro.samples = samples;
      ro.threads = threads;
      ro.cache_dir = args.cache_dir;
      const pipeline::Reference ref = pipeline::computeReference(scene, 0, w, h, ro);
      for (const Config& c : configs) {
        progress.step(scene.name + " " + c.label());
        pipeline::RenderOptions o;
        o.technique = c.technique;
        o.overrides = c.set;
        o.width = w;
        o.height = h;
        o.threads = threads;
        for (int i = 0; i < warmup; ++i)
          pipeline::render(scene, o);
        std::vector<double> totals;
        std::map<std::string, std::vector<double>> per_pass;
        pipeline::RenderResult last;
        for (int i = 0; i < runs; ++i) {
          last = pipeline::render(scene, o);
          totals.push_back(last.seconds);
          for (const pipeline::PassRecord& p : last.passes)
            per_pass[p.name].push_back(p.seconds);
        }
        const pipeline::VisibilityMetrics m = pipeline::compareVisibility(
            pipeline::surfaceValues(*last.visibility[0]).pixels, ref.visibility, ref.receiver);
        uint64_t shaded = 0;
        for (const pipeline::PassRecord& p : last.passes)
          shaded += p.counters.fragments_shaded;
        size_t bytes = 0;
        for (const pipeline::BufferInfo& b : last.buffers)
          bytes += b.bytes;
        nlohmann::json passes = nlohmann::json::object();
        for (const auto& [name, t] : per_pass)
          passes[name] = median(t) * 1e3;
        results.push_back({{"scene", scene.name},
                           {"size", {w, h}},
                           {"technique", c.technique},
                           {"parameters", last.params},
                           {"median_ms", median(totals) * 1e3},
                           {"pass_median_ms", passes},
                           {"metrics", m.json()},
                           {"fragments_shaded", shaded},
                           {"buffer_bytes", bytes},
                           {"threads", last.threads},
                           {"runs", runs},
                           {"reference", {{"samples", samples}, {"key", ref.key}}}});
        char line[512];
        std::snprintf(line, sizeof line,
                      "| %s | %dx%d | %s | %.2f | %.4f | %.4f | %.4f | %.4f | %llu | %.2f |\n",
                      scene.name.c_str(), w, h, c.label().c_str(), median(totals) * 1e3,
                      m.penumbra.rmse, m.penumbra.max_abs, m.receivers.rmse, m.receivers.over_1_32,
                      static_cast<unsigned long long>(shaded), bytes / 1048576.0);
        md << line;
      }
    }
  }
  progress.done();
  std::filesystem::create_directories(args.out_dir);
  const std::string json = nlohmann::json({{"sweep", args.sweep}, {"results", results}}).dump(2) + "\n";
  pipeline::writeFileAtomically(args.out_dir + "/bench.json", std::span<const char>(json.data(), json.size()));
  const std::string table = md.str();
  pipeline::writeFileAtomically(args.out_dir + "/bench.md", std::span<const char>(table.data(), table.size()));
  if (!args.quiet) std::fputs(table.c_str(), stdout);
  return 0;
}

}  // namespace cli
