// penumbra stress: the adversarial cases (pipeline/stress/) through every
// technique configuration, each row checked and classified; writes
// OUT/stress.json, report.md and sheets/, prints one line per case and one
// per bug, and exits 1 when an invariant broke. --quick: the cases and
// configurations of the suite's smoke run at 48 x 48. --curves: the
// stability curves (stability_curves.hpp) instead, OUT/curves.*. Everything asked for
// (case names, techniques) is validated before the first frame.
#include <algorithm>
#include <cstdio>
#include <set>

#include "pipeline/cli/commands.hpp"
#include "pipeline/cli/progress.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/scene/json_reader.hpp"
#include "pipeline/stress/stability_curves.hpp"
#include "pipeline/stress/stress_report.hpp"
#include "pipeline/stress/stress_run.hpp"

namespace cli {
namespace {

using pipeline::InputError;

std::vector<pipeline::StressCaseInfo> chosenCases(const StressArgs& args) {
  const std::vector<pipeline::StressCaseInfo> all = pipeline::stressCaseList();
  std::vector<std::string> names;
  names.reserve(all.size());
  for (const auto& c : all)
    names.push_back(c.name);
  for (const std::string& n : args.only)
    if (std::find(names.begin(), names.end(), n) == names.end()) {
      const std::string near = pipeline::nearestWord(n, names);
      throw InputError("--only " + n + ": no such stress case" +
                       (near.empty() ? "" : " (did you mean " + near + "?)"));
    }
  std::vector<pipeline::StressCaseInfo> chosen;
  for (const auto& c : all) {
    const bool named = std::find(args.only.begin(), args.only.end(), c.name) != args.only.end();
    if (args.only.empty() ? (!args.quick || c.quick) : named) chosen.push_back(c);
  }
  // The control comes first: every other case is judged against it.
  if (chosen.empty() || chosen.front().name != all.front().name)
    chosen.insert(chosen.begin(), all.front());
  return chosen;
}

std::vector<pipeline::StressConfig> chosenConfigs(const StressArgs& args) {
  for (const std::string& t : args.techniques)
    if (pipeline::findTechnique(t) == nullptr)
      throw InputError("--technique " + t + ": no such technique (penumbra list)");
  std::vector<pipeline::StressConfig> out;
  for (const pipeline::StressConfig& c : pipeline::stressConfigs(args.quick)) {
    if (!args.techniques.empty() && std::find(args.techniques.begin(), args.techniques.end(),
                                              c.technique) == args.techniques.end())
      continue;
    out.push_back(c);
  }
  return out;
}

std::string commandLine(const StressArgs& args) {
  std::string s = "penumbra stress";
  if (args.quick) s += " --quick";
  for (const std::string& n : args.only)
    s += " --only " + n;
  for (const std::string& t : args.techniques)
    s += " --technique " + t;
  if (args.size > 0) s += " --size " + std::to_string(args.size);
  if (args.samples > 0) s += " --samples " + std::to_string(args.samples);
  if (args.curves) s += " --curves";
  return s;
}

// --curves: the stability curves instead of the cases.
int runCurves(const StressArgs& args, const std::vector<pipeline::StressConfig>& configs) {
  if (!args.only.empty()) throw InputError("--only: the curves run the plate case alone");
  pipeline::CurveOptions o;
  o.quick = args.quick;
  o.size = args.size > 0 ? args.size : (args.quick ? 32 : 64);
  o.samples = args.samples > 0 ? args.samples : (args.quick ? 64 : 256);
  o.threads = args.threads;
  o.cache_dir = args.cache_dir;
  const size_t points =
      pipeline::curveScales(o.quick).size() + pipeline::curveOffsets(o.quick).size();
  Progress progress("curves", static_cast<int>(points * (configs.size() + 1)), args.quiet);
  o.progress = [&](const std::string& what) { progress.step(what); };
  const std::vector<pipeline::CurvePoint> curve = pipeline::stabilityCurves(configs, o);
  progress.done();
  pipeline::writeCurves(args.out_dir, commandLine(args), curve, o);
  if (!args.quiet) std::printf("wrote %s/curves.md\n", args.out_dir.c_str());
  return 0;
}

void printCase(const pipeline::StressCaseResult& r, bool quiet) {
  size_t counts[4] = {};
  for (const pipeline::StressRow& row : r.rows)
    ++counts[static_cast<int>(row.verdict)];
  for (const pipeline::StressRow& row : r.rows)
    if (row.verdict == pipeline::Verdict::Bug)
      std::fprintf(stderr, "BUG %s %s: %s\n", r.info.name.c_str(), row.config.label().c_str(),
                   row.why.c_str());
  if (!quiet)
    std::printf("%-28s %zu ok, %zu algorithm, %zu precision, %zu bugs\n", r.info.name.c_str(),
                counts[0], counts[1], counts[2], counts[3]);
}

}  // namespace

int runStress(const StressArgs& args) {
  if (args.curves) return runCurves(args, chosenConfigs(args));
  const std::vector<pipeline::StressCaseInfo> cases = chosenCases(args);
  const std::vector<pipeline::StressConfig> configs = chosenConfigs(args);
  pipeline::StressOptions o;
  o.size = args.size > 0 ? args.size : (args.quick ? 48 : 128);
  o.samples = args.samples > 0 ? args.samples : (args.quick ? 64 : 256);
  o.threads = args.threads;
  o.cache_dir = args.cache_dir;
  Progress progress("stress", static_cast<int>(cases.size() * (configs.size() + 1)), args.quiet);
  o.progress = [&](const std::string& what) { progress.step(what); };
  std::vector<pipeline::StressCaseResult> results;
  for (const pipeline::StressCaseInfo& info : cases) {
    const pipeline::StressCase c = pipeline::makeStressCase(info.name);
    const pipeline::StressCaseResult* control = results.empty() ? nullptr : &results.front();
    results.push_back(pipeline::runStressCase(c, configs, o, control));
  }
  progress.done();
  bool bug = false;
  for (const pipeline::StressCaseResult& r : results) {
    printCase(r, args.quiet);
    bug = bug || r.hasBug();
  }
  pipeline::writeStressReport(args.out_dir,
                              {commandLine(args), o.size, o.samples, args.threads, args.quick},
                              results, true);
  if (!args.quiet) std::printf("wrote %s/report.md\n", args.out_dir.c_str());
  return bug ? 1 : 0;
}

}  // namespace cli
