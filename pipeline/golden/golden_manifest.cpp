#include "pipeline/golden/golden_manifest.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "pipeline/frame/render.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/json_reader.hpp"
#include "raster/precision_model.hpp"

namespace pipeline {

nlohmann::json GoldenCase::recipe() const {
  nlohmann::json j = {{"scene", std::filesystem::path(scene).filename().string()},
                      {"technique", technique},
                      {"size", {width, height}}};
  if (!set.empty()) j["set"] = set;
  if (frame) j["frame"] = *frame;
  if (!precision.empty()) j["precision"] = precision;
  return j;
}

namespace {

void readCaseOptions(const JsonReader& j, GoldenCase& c) {
  if (j.has("precision")) {
    c.precision = j["precision"].string();
    if (!raster::presetModel(c.precision))
      j["precision"].fail("'" + c.precision + "' is not reference, d3d11 or llvmpipe");
  }
  if (j.has("size")) {
    const JsonReader s = j["size"];
    if (s.size() != 2) s.fail("expected [width, height]");
    c.width = s[0].integer(1, kMaxSceneSize);
    c.height = s[1].integer(1, kMaxSceneSize);
  }
  if (j.has("set")) {
    const JsonReader set = j["set"];
    set.expectObject();
    for (const auto& [k, v] : set.value().items())
      c.set[k] = v.is_string() ? v.get<std::string>() : v.dump();
  }
}

}  // namespace

std::vector<GoldenCase> loadGoldenManifest(const std::string& dir) {
  const std::string path = dir + "/manifest.json";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": no golden manifest");
  std::ostringstream text;
  text << in.rdbuf();
  const nlohmann::json doc = parseJson(text.str(), path);
  const JsonReader root(doc, path);
  root.keys({"description", "cases", "matrix"});
  std::vector<GoldenCase> cases;
  auto resolve = [&](const std::string& scene) {
    return (std::filesystem::path(dir) / scene).lexically_normal().string();
  };
  if (root.has("matrix")) {
    const JsonReader m = root["matrix"];
    m.keys({"scenes", "techniques", "size", "set", "precision"});
    std::vector<std::string> ids;
    const JsonReader t = m["techniques"];
    if (t.value().is_string()) {
      if (t.string() != "all") t.fail("expected \"all\" or a list of technique ids");
      for (const auto& tech : techniques())
        ids.push_back(tech->info().id);
    } else {
      for (size_t i = 0; i < t.size(); ++i)
        ids.push_back(t[i].string());
    }
    const JsonReader scenes = m["scenes"];
    for (size_t i = 0; i < scenes.size(); ++i) {
      const std::string scene = scenes[i].string();
      for (const std::string& id : ids) {
        GoldenCase c;
        c.name = std::filesystem::path(scene).stem().string() + "." + id;
        c.scene = resolve(scene);
        c.technique = id;
        readCaseOptions(m, c);
        cases.push_back(std::move(c));
      }
    }
  }
  if (root.has("cases")) {
    const JsonReader list = root["cases"];
    for (size_t i = 0; i < list.size(); ++i) {
      const JsonReader j = list[i];
      j.keys({"name", "scene", "technique", "size", "set", "frame", "precision"});
      GoldenCase c;
      c.name = j["name"].string();
      c.scene = resolve(j["scene"].string());
      c.technique = j["technique"].string();
      readCaseOptions(j, c);
      if (j.has("frame")) c.frame = j["frame"].integer(0, kMaxFrame);
      cases.push_back(std::move(c));
    }
  }
  for (size_t i = 0; i < cases.size(); ++i)
    for (size_t k = 0; k < i; ++k)
      if (cases[i].name == cases[k].name)
        throw InputError(path + ": two cases named " + cases[i].name);
  return cases;
}

std::vector<std::string> staleGoldens(const std::string& dir,
                                      const std::vector<GoldenCase>& cases) {
  std::set<std::string> names;
  for (const GoldenCase& c : cases)
    names.insert(c.name);
  std::set<std::string> stale;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::filesystem::path& p = e.path();
    std::string name;
    if (e.is_directory(ec)) {
      // A golden's folder holds its images; any other folder (a report
      // folder someone put here) is not a golden.
      if (!std::filesystem::exists(p.string() + ".json", ec)) continue;
      name = p.filename().string();
    } else if (p.extension() == ".json" && p.filename() != "manifest.json") {
      name = p.stem().string();
    } else {
      continue;
    }
    if (!names.count(name)) stale.insert(name);
  }
  return {stale.begin(), stale.end()};
}

std::vector<GoldenBuffer> renderGoldenCase(const GoldenCase& c, int threads) {
  const Scene scene = loadScene(c.scene, c.frame, "golden case " + c.name + ": frame");
  RenderOptions o;
  o.technique = c.technique;
  o.width = c.width;
  o.height = c.height;
  o.overrides = c.set;
  o.overrides_from = "golden case " + c.name + ": set";
  o.threads = threads;
  if (!c.precision.empty()) o.precision = *raster::presetModel(c.precision);
  return goldenBuffers(render(scene, o), o.precision);
}

}  // namespace pipeline
