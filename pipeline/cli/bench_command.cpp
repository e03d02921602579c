// penumbra bench: run time against error for every configuration of a sweep
// — scenes x sizes x technique configurations — in one table. Per scene and
// size the Embree reference is computed once (cached); per configuration,
// `warmup` untimed renders, then `runs` timed ones: the median wall time in
// total and per pass, the error of V against the reference (receivers and
// penumbra), and the deterministic counters and buffer memory of the last
// run; every light of a scene is judged (an RGB emission scene is three
// lights), its pixels pooled. A configuration with technique "reference" times the Embree
// reference itself at its `samples` (seed 2, no cache, the fast mode: native
// ISA and packets, reference.hpp), the row a user would
// pick instead: every other row's time is also shown as a ratio against the
// fastest reference row of equal or lower penumbra RMSE. Writes
// OUT/results.json, results.csv and bench.md. `--shard i/n` runs the i-th of
// n disjoint slices of the jobs; `--merge FILES` combines results.json files.
//
// Sweep file: {"scenes": ["../data/scenes/default.json", ...] (relative to
// the sweep file; an entry {"path": ..., "light_radius": R} sets every
// sphere and disk light's radius, the scene named NAME_rR),
// "sizes": [[512, 512]], "runs": 5, "warmup": 1,
// "reference_samples": 1024, "threads": 0,
// "configs": [{"technique": "pcf", "set": {"kernel": "3"}},
//             {"technique": "reference", "set": {"samples": 64}}, ...]}
// --quick: a built-in sweep (default scene, 128 x 128) that finishes within
// two minutes on the 2-core machine.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "pipeline/cli/commands.hpp"
#include "pipeline/cli/progress.hpp"
#include "pipeline/frame/build_info.hpp"
#include "pipeline/frame/render.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/io/atomic_file.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/data_dir.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/json_reader.hpp"

namespace cli {

using pipeline::InputError;

namespace {

constexpr const char* kQuickSweep = R"({
  "scenes": ["default.json"], "sizes": [[128, 128]], "runs": 3, "warmup": 1,
  "reference_samples": 256, "threads": 0,
  "configs": [{"technique": "none"}, {"technique": "hard-sv"}, {"technique": "hard-sm"},
              {"technique": "pcf", "set": {"kernel": 3}}, {"technique": "accum", "set": {"samples": 16}},
              {"technique": "accum", "set": {"samples": 16, "buffer": "rgba8"}},
              {"technique": "wedge02"}, {"technique": "ssv03"},
              {"technique": "reference", "set": {"samples": 16}},
              {"technique": "reference", "set": {"samples": 64}}]
})";

struct Config {
  std::string technique;
  std::map<std::string, std::string> set;
  std::string label() const {
    std::string s = technique;
    for (const auto& [k, v] : set)
      s.append(" ").append(k).append("=").append(v);
    return s;
  }
};

struct Sweep {
  std::vector<pipeline::Scene> scenes;
  std::vector<std::pair<int, int>> sizes;
  int runs = 5, warmup = 1, samples = 1024, threads = 0;
  std::vector<Config> configs;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A sweep's scene: a path, or {"path": ..., "light_radius": R} for the
// scene with every sphere and disk light of radius R (a light-radius
// series, as the 2007 occlusion-camera paper's Figure 9), named
// NAME_rR so its rows stay apart.
pipeline::Scene sweepScene(const pipeline::JsonReader& entry, const std::string& base) {
  if (entry.value().is_string())
    return pipeline::loadScene((std::filesystem::path(base) / entry.string()).string());
  entry.keys({"path", "light_radius"});
  pipeline::Scene scene =
      pipeline::loadScene((std::filesystem::path(base) / entry["path"].string()).string());
  if (!entry.has("light_radius")) return scene;
  const double radius = entry["light_radius"].number(0.0, 1e6);
  for (pipeline::Light& l : scene.lights) {
    if (l.type == pipeline::LightType::Rect)
      entry["light_radius"].fail("scene " + scene.name + " has a rect light, which has no radius");
    l.radius = radius;
  }
  std::ostringstream name;
  name << scene.name << "_r" << radius;
  scene.name = name.str();
  return scene;
}

Sweep parseSweep(const std::string& text, const std::string& where, const std::string& base) {
  const nlohmann::json doc = pipeline::parseJson(text, where);
  const pipeline::JsonReader root(doc, where);
  root.keys({"description", "scenes", "sizes", "runs", "warmup", "reference_samples", "threads",
             "configs"});
  Sweep s;
  const pipeline::JsonReader sj = root["scenes"];
  for (size_t i = 0; i < sj.size(); ++i)
    s.scenes.push_back(sweepScene(sj[i], base));
  const pipeline::JsonReader zj = root["sizes"];
  for (size_t i = 0; i < zj.size(); ++i) {
    if (zj[i].size() != 2) zj[i].fail("expected [width, height]");
    s.sizes.emplace_back(zj[i][0].integer(1, pipeline::kMaxSceneSize),
                         zj[i][1].integer(1, pipeline::kMaxSceneSize));
  }
  if (root.has("runs")) s.runs = root["runs"].integer(1, 1000);
  if (root.has("warmup")) s.warmup = root["warmup"].integer(0, 100);
  if (root.has("reference_samples")) s.samples = root["reference_samples"].integer(1, 65536);
  if (root.has("threads")) s.threads = root["threads"].integer(0, 1024);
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
    if (c.technique == "reference") {
      for (const auto& [k, v] : c.set)
        if (k != "samples") cj[i]["set"].fail("a reference row takes only `samples`");
      if (!c.set.count("samples")) cj[i].fail("a reference row needs set.samples");
      pipeline::stratifiedSamples(std::stoi(c.set.at("samples")), 2);  // a perfect square?
    }
    s.configs.push_back(c);
  }
  // Every technique configuration is validated before the long work starts.
  for (const pipeline::Scene& scene : s.scenes) {
    for (const Config& c : s.configs) {
      if (c.technique == "reference") continue;
      pipeline::RenderOptions o;
      o.technique = c.technique;
      o.overrides = c.set;
      o.width = o.height = 8;
      pipeline::render(scene, o);
    }
  }
  return s;
}

// Ratio of each technique row's time to the fastest reference row (same
// scene and size) with equal or lower penumbra RMSE.
void addRatios(nlohmann::json& results) {
  for (nlohmann::json& r : results) {
    if (r["technique"] == "reference") continue;
    double best = -1.0;
    for (const nlohmann::json& e : results) {
      if (e["technique"] != "reference" || e["scene"] != r["scene"] || e["size"] != r["size"])
        continue;
      if (e["metrics"]["penumbra"]["rmse"].get<double>() >
          r["metrics"]["penumbra"]["rmse"].get<double>())
        continue;
      const double t = e["median_ms"].get<double>();
      if (best < 0.0 || t < best) best = t;
    }
    r["ratio_to_reference"] =
        best > 0.0 ? nlohmann::json(r["median_ms"].get<double>() / best) : nlohmann::json(nullptr);
  }
}

// The ground truth of every light of a scene at one size, pooled: each
// light's V one after the other, so a technique's metrics judge them all
// (an RGB emission scene is three lights).
struct Truth {
  std::vector<float> v;
  std::vector<uint8_t> mask;
  std::vector<std::string> keys;  // each light's reference key
};

Truth groundTruth(const pipeline::Scene& scene, int w, int h, int samples, int threads,
                  const std::string& cache_dir) {
  Truth t;
  for (size_t l = 0; l < scene.lights.size(); ++l) {
    pipeline::ReferenceOptions ro;
    ro.samples = samples;
    ro.threads = threads;
    ro.cache_dir = cache_dir;
    const pipeline::Reference r = pipeline::computeReference(scene, static_cast<int>(l), w, h, ro);
    t.v.insert(t.v.end(), r.visibility.begin(), r.visibility.end());
    t.mask.insert(t.mask.end(), r.receiver.begin(), r.receiver.end());
    t.keys.push_back(r.key);
  }
  return t;
}

// Every light's V of a frame, pooled in light order.
std::vector<float> allLights(const pipeline::RenderResult& r) {
  std::vector<float> v;
  for (const auto& surface : r.visibility) {
    const std::vector<float> l = pipeline::surfaceValues(*surface).pixels;
    v.insert(v.end(), l.begin(), l.end());
  }
  return v;
}

struct Timed {
  std::vector<double> totals;  // seconds per timed run
  std::vector<float> v;        // every light's V, pooled
};

// A reference row: the Embree reference itself at the row's samples (seed 2,
// the fast mode: the fastest honest ray tracer), every light, timed.
Timed referenceRow(const pipeline::Scene& scene, const Config& c, int w, int h, const Sweep& sweep,
                   int threads, nlohmann::json& row) {
  pipeline::ReferenceOptions ro;
  ro.samples = std::stoi(c.set.at("samples"));
  ro.seed = 2;  // not the reference's own samples
  ro.threads = threads;
  ro.fast = true;
  Timed timed;
  for (int i = 0; i < sweep.warmup + sweep.runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<float> v;
    for (size_t l = 0; l < scene.lights.size(); ++l) {
      const pipeline::Reference r =
          pipeline::computeReference(scene, static_cast<int>(l), w, h, ro);
      v.insert(v.end(), r.visibility.begin(), r.visibility.end());
    }
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (i >= sweep.warmup) timed.totals.push_back(t);
    timed.v = std::move(v);
  }
  row["parameters"] = {{"samples", ro.samples}, {"seed", 2}, {"mode", "fast"}};
  row["fragments_shaded"] = 0;
  row["buffer_bytes"] = static_cast<uint64_t>(w) * h * 5 * scene.lights.size();  // V, mask
  row["threads"] = threads;
  return timed;
}

// A technique row: warm-up renders, then timed ones; the last one's
// counters, per-pass medians and buffers.
Timed techniqueRow(const pipeline::Scene& scene, const Config& c, int w, int h, const Sweep& sweep,
                   int threads, nlohmann::json& row) {
  pipeline::RenderOptions o;
  o.technique = c.technique;
  o.overrides = c.set;
  o.width = w;
  o.height = h;
  o.threads = threads;
  for (int i = 0; i < sweep.warmup; ++i)
    pipeline::render(scene, o);
  std::map<std::string, std::vector<double>> per_pass;
  pipeline::RenderResult last;
  Timed timed;
  for (int i = 0; i < sweep.runs; ++i) {
    last = pipeline::render(scene, o);
    timed.totals.push_back(last.seconds);
    for (const pipeline::PassRecord& p : last.passes)
      per_pass[p.name].push_back(p.seconds);
  }
  timed.v = allLights(last);
  uint64_t shaded = 0, written = 0, tiles = 0;
  for (const pipeline::PassRecord& p : last.passes) {
    shaded += p.counters.fragments_shaded;
    written += p.counters.fragments_written;
    tiles += p.counters.tiles_touched;
  }
  size_t bytes = 0;
  for (const pipeline::BufferInfo& b : last.buffers)
    bytes += b.bytes;
  nlohmann::json passes = nlohmann::json::object();
  for (const auto& [name, t] : per_pass)
    passes[name] = median(t) * 1e3;
  row["parameters"] = last.params;
  row["pass_median_ms"] = passes;
  row["fragments_shaded"] = shaded;
  row["fragments_written"] = written;
  row["tiles_touched"] = tiles;
  row["buffer_bytes"] = bytes;
  row["threads"] = last.threads;
  return timed;
}

// A technique with an exact twin (an `arithmetic` parameter), run emulated:
// its error split into precision (against the twin, on the reference's
// penumbra) and algorithm (the twin against the reference), the twin
// rendered once, untimed.
void splitAgainstTwin(const pipeline::Scene& scene, const Config& c, int w, int h, int threads,
                      const std::vector<float>& v, const Truth& truth, nlohmann::json& row) {
  const pipeline::Technique* t = pipeline::findTechnique(c.technique);
  if (t == nullptr) return;
  const auto& params = t->info().params;
  const bool has_twin = std::any_of(params.begin(), params.end(), [](const pipeline::ParamSpec& p) {
    return p.name == "arithmetic";
  });
  const auto a = c.set.find("arithmetic");
  if (!has_twin || (a != c.set.end() && a->second == "exact")) return;
  pipeline::RenderOptions o;
  o.technique = c.technique;
  o.overrides = c.set;
  o.overrides["arithmetic"] = "exact";
  o.width = w;
  o.height = h;
  o.threads = threads;
  const std::vector<float> tv = allLights(pipeline::render(scene, o));
  row["precision"] = pipeline::compareVisibility(v, tv, truth.mask, truth.v).json();
  row["algorithm"] = pipeline::compareVisibility(tv, truth.v, truth.mask).json();
}

// The penumbra RMSE of one part of a row's split, or "-".
std::string splitRmse(const nlohmann::json& r, const char* part) {
  if (!r.contains(part)) return "-";
  char s[32];
  std::snprintf(s, sizeof s, "%.4f", r[part]["penumbra"]["rmse"].get<double>());
  return s;
}

void writeOutputs(const nlohmann::json& results, std::pair<int, int> shard,
                  const std::string& out_dir, bool quiet) {
  std::ostringstream md, csv;
  md << "| scene | size | configuration | median ms | x reference | penumbra RMSE | penumbra max |"
        " receivers RMSE | > 1/32 | precision RMSE | algorithm RMSE | fragments shaded | buffer MB "
        "|\n"
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  csv << "scene,width,height,configuration,median_ms,ratio_to_reference,penumbra_rmse,"
         "penumbra_max,receivers_rmse,receivers_over_1_32,precision_rmse,algorithm_rmse,"
         "fragments_shaded,buffer_bytes\n";
  for (const nlohmann::json& r : results) {
    const auto& pen = r["metrics"]["penumbra"];
    const auto& rec = r["metrics"]["receivers"];
    const std::string ratio = r.contains("ratio_to_reference") && !r["ratio_to_reference"].is_null()
                                  ? std::to_string(r["ratio_to_reference"].get<double>())
                                  : "";
    const std::string precision = splitRmse(r, "precision"), algorithm = splitRmse(r, "algorithm");
    char line[768];
    std::snprintf(
        line, sizeof line,
        "| %s | %dx%d | %s | %.2f | %s | %.4f | %.4f | %.4f | %.4f | %s | %s | %llu | %.2f |\n",
        r["scene"].get<std::string>().c_str(), r["size"][0].get<int>(), r["size"][1].get<int>(),
        r["configuration"].get<std::string>().c_str(), r["median_ms"].get<double>(),
        ratio.empty() ? "-" : ratio.substr(0, 6).c_str(), pen["rmse"].get<double>(),
        pen["max_abs"].get<double>(), rec["rmse"].get<double>(),
        rec["share_over_1_32"].get<double>(), precision.c_str(), algorithm.c_str(),
        static_cast<unsigned long long>(r["fragments_shaded"].get<uint64_t>()),
        r["buffer_bytes"].get<double>() / 1048576.0);
    md << line;
    std::snprintf(
        line, sizeof line, "%s,%d,%d,\"%s\",%.6f,%s,%.8f,%.8f,%.8f,%.8f,%s,%s,%llu,%llu\n",
        r["scene"].get<std::string>().c_str(), r["size"][0].get<int>(), r["size"][1].get<int>(),
        r["configuration"].get<std::string>().c_str(), r["median_ms"].get<double>(), ratio.c_str(),
        pen["rmse"].get<double>(), pen["max_abs"].get<double>(), rec["rmse"].get<double>(),
        rec["share_over_1_32"].get<double>(), precision == "-" ? "" : precision.c_str(),
        algorithm == "-" ? "" : algorithm.c_str(),
        static_cast<unsigned long long>(r["fragments_shaded"].get<uint64_t>()),
        static_cast<unsigned long long>(r["buffer_bytes"].get<uint64_t>()));
    csv << line;
  }
  std::map<std::string, int> lights;
  for (const nlohmann::json& r : results)
    lights[r["scene"].get<std::string>()] = r.value("lights", 1);
  md << "\nEvery light of a scene is judged, its pixels pooled:";
  for (const auto& [scene, n] : lights)
    md << " " << scene << " " << n << (n == 1 ? " light;" : " lights;");
  md << "\n";
  std::filesystem::create_directories(out_dir);
  auto write = [&](const std::string& name, const std::string& text) {
    pipeline::writeFileAtomically(out_dir + "/" + name,
                                  std::span<const char>(text.data(), text.size()));
  };
  const nlohmann::json doc = {{"penumbra", pipeline::buildInfoJson()},
                              {"shard", {{"index", shard.first}, {"count", shard.second}}},
                              {"results", results}};
  write("results.json", doc.dump(2) + "\n");
  write("results.csv", csv.str());
  write("bench.md", md.str());
  if (!quiet) std::fputs(md.str().c_str(), stdout);
}

}  // namespace

std::pair<int, int> parseShard(const std::string& text) {
  const size_t slash = text.find('/');
  try {
    if (slash != std::string::npos) {
      const int i = std::stoi(text.substr(0, slash)), n = std::stoi(text.substr(slash + 1));
      if (n >= 1 && i >= 0 && i < n) return {i, n};
    }
  } catch (const std::exception&) {
  }
  throw InputError("--shard " + text + ": expected i/n with 0 <= i < n, such as 0/4");
}

// The shards' results.json files joined, in the order given. Refused (exit
// 2): a file that is not one, a shard given twice, files of different shard
// counts, a shard missing, or one row (scene, size, configuration) twice.
nlohmann::json mergeShards(const std::vector<std::string>& files) {
  nlohmann::json all = nlohmann::json::array();
  std::map<int, std::string> seen;
  int count = 0;
  std::set<std::string> rows;
  for (const std::string& f : files) {
    std::ifstream in(f, std::ios::binary);
    if (!in) throw InputError(f + ": no such results file");
    std::ostringstream t;
    t << in.rdbuf();
    const nlohmann::json doc = pipeline::parseJson(t.str(), f);
    if (!doc.is_object() || !doc.contains("results") || !doc["results"].is_array()) {
      throw InputError(f + ": not a results.json of penumbra bench");
    }
    if (doc.contains("shard")) {
      const int i = doc["shard"].value("index", 0), n = doc["shard"].value("count", 1);
      const std::string name = std::to_string(i) + "/" + std::to_string(n);
      if (count != 0 && n != count) {
        throw InputError(std::string(f)
                             .append(": shard ")
                             .append(name)
                             .append(" is not of the ")
                             .append(std::to_string(count))
                             .append(" shards of ")
                             .append(seen.begin()->second));
      }
      count = n;
      if (const auto [it, fresh] = seen.emplace(i, f); !fresh)
        throw InputError(std::string(f)
                             .append(": shard ")
                             .append(name)
                             .append(" is already in ")
                             .append(it->second));
    }
    for (const nlohmann::json& r : doc["results"]) {
      std::string key = r.value("scene", "");
      key.append(" ").append(r["size"].dump()).append(" ").append(r.value("configuration", ""));
      if (!rows.insert(key).second)
        throw InputError(std::string(f).append(": the row ").append(key).append(" is given twice"));
      all.push_back(r);
    }
  }
  for (int i = 0; i < count; ++i) {
    if (!seen.count(i)) {
      throw InputError("bench --merge: shard " + std::to_string(i) + "/" + std::to_string(count) +
                       " is missing (give every shard's results.json)");
    }
  }
  return all;
}

int runBench(const BenchArgs& args) {
  if (!args.merge.empty()) {
    nlohmann::json all = mergeShards(args.merge);
    addRatios(all);
    writeOutputs(all, {0, 1}, args.out_dir, args.quiet);
    return 0;
  }
  Sweep sweep;
  if (args.quick) {
    sweep = parseSweep(kQuickSweep, "--quick", pipeline::sceneDirectory());
  } else {
    if (args.sweep.empty()) throw InputError("bench: give a sweep file, --quick or --merge");
    std::ifstream in(args.sweep, std::ios::binary);
    if (!in) throw InputError(args.sweep + ": no such sweep file");
    std::ostringstream text;
    text << in.rdbuf();
    sweep = parseSweep(text.str(), args.sweep,
                       std::filesystem::path(args.sweep).parent_path().string());
  }
  const int threads = args.threads >= 0 ? args.threads : sweep.threads;
  const auto [shard, shards] = args.shard.empty() ? std::pair{0, 1} : parseShard(args.shard);

  struct Job {
    size_t scene, size, config;
  };
  std::vector<Job> jobs;
  for (size_t s = 0; s < sweep.scenes.size(); ++s)
    for (size_t z = 0; z < sweep.sizes.size(); ++z)
      for (size_t c = 0; c < sweep.configs.size(); ++c)
        jobs.push_back({s, z, c});
  std::vector<Job> mine;
  for (size_t j = 0; j < jobs.size(); ++j)
    if (static_cast<int>(j % shards) == shard) mine.push_back(jobs[j]);

  nlohmann::json results = nlohmann::json::array();
  Progress progress("bench", static_cast<int>(mine.size()), args.quiet);
  std::map<std::pair<size_t, size_t>, Truth> truths;
  for (const Job& job : mine) {
    const pipeline::Scene& scene = sweep.scenes[job.scene];
    const auto [w, h] = sweep.sizes[job.size];
    const Config& c = sweep.configs[job.config];
    progress.step(scene.name + " " + c.label());
    auto it = truths.find({job.scene, job.size});
    if (it == truths.end()) {
      it = truths
               .emplace(std::pair{job.scene, job.size},
                        groundTruth(scene, w, h, sweep.samples, threads, args.cache_dir))
               .first;
    }
    const Truth& truth = it->second;
    nlohmann::json row = {{"scene", scene.name},
                          {"penumbra", pipeline::buildInfoJson()},
                          {"size", {w, h}},
                          {"configuration", c.label()},
                          {"technique", c.technique},
                          {"runs", sweep.runs},
                          {"lights", scene.lights.size()},
                          {"reference", {{"samples", sweep.samples}, {"keys", truth.keys}}}};
    const Timed timed = c.technique == "reference"
                            ? referenceRow(scene, c, w, h, sweep, threads, row)
                            : techniqueRow(scene, c, w, h, sweep, threads, row);
    row["median_ms"] = median(timed.totals) * 1e3;
    row["metrics"] = pipeline::compareVisibility(timed.v, truth.v, truth.mask).json();
    splitAgainstTwin(scene, c, w, h, threads, timed.v, truth, row);
    results.push_back(row);
  }
  progress.done();
  addRatios(results);
  writeOutputs(results, {shard, shards}, args.out_dir, args.quiet);
  return 0;
}

}  // namespace cli
