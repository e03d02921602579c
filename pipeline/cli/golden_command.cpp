// penumbra golden check DIR / update DIR: the golden cases of DIR/manifest.json
// rendered and compared with (check) or written to (update) their goldens.
// check: every selected case runs; exit 0 when every golden matches, 1
// otherwise (a case that cannot render is a failure naming it), each
// problem on a line; difference images under --report. update: only the
// cases named with --only (or --all), all rendered before anything is
// written; prints what changed; refused when CI=true unless --force.
// check also warns of goldens no case names (stale: a renamed or removed
// case), which prune removes (refused when CI=true unless --force). check
// --shard i/n checks the cases whose manifest index % n == i; merge joins
// the shards' --json reports into the whole run's summary, JSON and JUnit.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>
#include <utility>

#include "pipeline/cli/commands.hpp"
#include "pipeline/golden/golden_manifest.hpp"
#include "pipeline/golden/golden_report.hpp"
#include "pipeline/io/atomic_file.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/json_reader.hpp"

namespace cli {

using pipeline::InputError;

namespace {

// Every name given with --only must be a case of the manifest: a typo is an
// InputError naming the nearest case, never an empty selection that passes.
void requireCases(const std::string& command, const GoldenArgs& args,
                  const std::vector<pipeline::GoldenCase>& cases) {
  std::vector<std::string> names;
  for (const pipeline::GoldenCase& c : cases)
    names.push_back(c.name);
  for (const std::string& n : args.only) {
    if (std::find(names.begin(), names.end(), n) == names.end()) {
      const std::string near = pipeline::nearestWord(n, names);
      throw InputError(command + ": no case " + n + " in " + args.dir + "/manifest.json" +
                       (near.empty() ? std::string() : " (did you mean " + near + "?)"));
    }
  }
}

bool selected(const GoldenArgs& args, const pipeline::GoldenCase& c) {
  return args.all || args.only.empty() ||
         std::find(args.only.begin(), args.only.end(), c.name) != args.only.end();
}

const char* statusName(pipeline::GoldenCheck::Status s) {
  switch (s) {
    case pipeline::GoldenCheck::Status::Match:
      return "ok";
    case pipeline::GoldenCheck::Status::Mismatch:
      return "mismatch";
    case pipeline::GoldenCheck::Status::Missing:
      return "missing";
    case pipeline::GoldenCheck::Status::Corrupt:
      return "corrupt";
  }
  return "mismatch";
}

// One case rendered and checked (never throws: a case that cannot render is
// its result).
pipeline::GoldenCaseResult checkCase(const GoldenArgs& args, const pipeline::GoldenCase& c) {
  pipeline::GoldenCaseResult result;
  result.name = c.name;
  const auto start = std::chrono::steady_clock::now();
  // The case's report images of an earlier run go first: the folder shows
  // this run's failures only.
  if (!args.report_dir.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(std::filesystem::path(args.report_dir) / c.name, ec);
  }
  try {
    const pipeline::GoldenCheck r = pipeline::checkGolden(
        args.dir, c.name, pipeline::renderGoldenCase(c, args.threads), args.report_dir);
    result.status = statusName(r.status);
    result.messages = r.messages;
  } catch (const std::exception& e) {
    result.status = "cannot-render";
    result.messages = {std::string("cannot render: ") + e.what()};
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void printResult(const GoldenArgs& args, const pipeline::GoldenCaseResult& r) {
  if (args.json) return;
  if (r.passed()) {
    if (!args.quiet) std::printf("ok       %s\n", r.name.c_str());
  } else if (r.status == "cannot-render") {
    std::printf("FAILED   %s: %s\n", r.name.c_str(), r.messages.front().c_str());
  } else {
    for (const std::string& m : r.messages)
      std::printf("%s\n", m.c_str());
  }
}

void printSummary(const GoldenArgs& args, const pipeline::GoldenReport& report) {
  const int bad = report.failures(), unrunnable = report.errors();
  if (args.json) {
    std::printf("%s\n", report.json().dump(2).c_str());
    return;
  }
  for (const std::string& name : report.stale)
    std::printf("stale    %s: no case in %s/manifest.json names it (golden prune removes it)\n",
                name.c_str(), args.dir.c_str());
  for (const int s : report.missing_shards)
    std::printf("FAILED   shard %d/%d: no report, its cases were not checked\n", s, report.shards);
  if (args.quiet && bad + unrunnable == 0 && report.missing_shards.empty()) return;
  if (report.cases.size() == report.manifest_cases) {
    std::printf("%zu golden cases, %d not matching", report.manifest_cases, bad);
  } else {
    std::printf("%zu of %zu golden cases checked", report.cases.size(), report.manifest_cases);
    if (report.shards > 1) std::printf(" (shard %d/%d)", report.shard, report.shards);
    std::printf(", %d not matching", bad);
  }
  if (unrunnable > 0) std::printf(", %d could not render", unrunnable);
  if (!report.stale.empty()) std::printf(", %zu stale", report.stale.size());
  std::printf("\n");
}

void writeJunit(const std::string& path, const pipeline::GoldenReport& report) {
  if (path.empty()) return;
  const std::string xml = report.junit();
  pipeline::writeFileAtomically(path, std::span<const char>(xml.data(), xml.size()));
}

// The summary, the JUnit file and the exit code of a report (check's, or
// merge's): 1 when a case failed or could not render or a shard is missing.
int finishReport(const GoldenArgs& args, const pipeline::GoldenReport& report) {
  printSummary(args, report);
  writeJunit(args.junit, report);
  return report.failures() + report.errors() + report.missing_shards.size() == 0 ? 0 : 1;
}

// --junit FILE is checked before any case renders: its folder must exist
// and FILE must not be a folder.
void checkJunitPath(const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  const std::filesystem::path p(path);
  if (std::filesystem::is_directory(p, ec))
    throw InputError("--junit " + path + ": is a folder, not a file");
  const std::filesystem::path parent = p.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    throw InputError("--junit " + path + ": no folder " + parent.string());
}

}  // namespace

// Every selected case runs and is reported, one that cannot render (a
// parameter its technique lacks, a scene it cannot use) as a failure naming
// the case; exit 1 when any case failed. --json and --junit give the same
// report to machines.
int runGoldenCheck(const GoldenArgs& args) {
  const std::vector<pipeline::GoldenCase> cases = pipeline::loadGoldenManifest(args.dir);
  requireCases("golden check", args, cases);
  checkJunitPath(args.junit);
  pipeline::GoldenReport report;
  report.dir = args.dir;
  report.manifest_cases = cases.size();
  if (!args.shard.empty()) std::tie(report.shard, report.shards) = parseShard(args.shard);
  for (size_t k = 0; k < cases.size(); ++k) {
    if (!selected(args, cases[k]) || static_cast<int>(k % report.shards) != report.shard) continue;
    report.cases.push_back(checkCase(args, cases[k]));
    report.cases.back().index = k;
    printResult(args, report.cases.back());
  }
  report.stale = pipeline::staleGoldens(args.dir, cases);
  return finishReport(args, report);
}

// The shards' reports (golden check --json --shard i/n, one file each)
// joined: every case in manifest order, a shard given twice refused, a
// shard none gives a failure; printed and exited as check does.
int runGoldenMerge(const GoldenArgs& args) {
  checkJunitPath(args.junit);
  std::vector<pipeline::GoldenReport> parts;
  for (const std::string& f : args.reports) {
    std::ifstream in(f, std::ios::binary);
    if (!in) throw InputError("golden merge: " + f + ": no such report");
    std::ostringstream text;
    text << in.rdbuf();
    parts.push_back(pipeline::GoldenReport::fromJson(pipeline::parseJson(text.str(), f), f));
  }
  GoldenArgs shown = args;
  shown.dir = parts.front().dir;
  const pipeline::GoldenReport all = pipeline::mergeGoldenReports(parts, args.reports);
  for (const pipeline::GoldenCaseResult& r : all.cases)
    printResult(shown, r);
  return finishReport(shown, all);
}

// Every named case is rendered before the first file is written: a case
// that cannot render is an error naming it, and nothing is written.
int runGoldenUpdate(const GoldenArgs& args) {
  if (!pipeline::goldenUpdateAllowed(args.force)) {
    throw InputError("golden update: refusing to rewrite goldens in CI (CI=true); use --force");
  }
  if (args.only.empty() && !args.all) {
    throw InputError("golden update: name the cases to rewrite with --only NAME, or --all");
  }
  const std::vector<pipeline::GoldenCase> cases = pipeline::loadGoldenManifest(args.dir);
  requireCases("golden update", args, cases);
  std::vector<std::pair<const pipeline::GoldenCase*, std::vector<pipeline::GoldenBuffer>>> frames;
  for (const pipeline::GoldenCase& c : cases) {
    if (!selected(args, c)) continue;
    try {
      frames.emplace_back(&c, pipeline::renderGoldenCase(c, args.threads));
    } catch (const InputError& e) {
      throw InputError("golden update: case " + c.name +
                       " cannot render (nothing written): " + e.what());
    }
  }
  int changed = 0;
  for (const auto& [c, buffers] : frames) {
    const std::string changes = pipeline::writeGolden(args.dir, c->name, buffers, c->recipe());
    if (changes.empty()) {
      if (!args.quiet) std::printf("unchanged %s\n", c->name.c_str());
    } else {
      ++changed;
      std::fputs(changes.c_str(), stdout);
    }
  }
  if (!args.quiet) std::printf("%d golden cases changed\n", changed);
  return 0;
}

// The goldens no case names, removed (NAME.json and NAME/); refused in CI.
int runGoldenPrune(const GoldenArgs& args) {
  if (!pipeline::goldenUpdateAllowed(args.force))
    throw InputError("golden prune: refusing to remove goldens in CI (CI=true); use --force");
  const std::vector<pipeline::GoldenCase> cases = pipeline::loadGoldenManifest(args.dir);
  const std::vector<std::string> stale = pipeline::staleGoldens(args.dir, cases);
  for (const std::string& name : stale) {
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::path(args.dir) / name;
    std::filesystem::remove_all(base, ec);
    std::filesystem::remove(base.string() + ".json", ec);
    if (ec)
      throw std::runtime_error("golden prune: cannot remove " + base.string() +
                               ".json: " + ec.message());
    if (!args.quiet) std::printf("removed  %s\n", name.c_str());
  }
  if (!args.quiet) std::printf("%zu stale golden(s) removed\n", stale.size());
  return 0;
}

}  // namespace cli
