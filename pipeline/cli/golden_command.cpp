// penumbra golden check DIR / update DIR: the golden cases of DIR/manifest.json
// rendered and compared with (check) or written to (update) their goldens.
// check: exit 0 when every golden matches, 1 otherwise, each problem on a
// line; difference images under --report. update: only the cases named with
// --only (or --all), prints what changed; refused when CI=true unless --force.
#include <algorithm>
#include <cstdio>

#include "pipeline/cli/commands.hpp"
#include "pipeline/golden/golden_manifest.hpp"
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

}  // namespace

int runGoldenCheck(const GoldenArgs& args) {
  const std::vector<pipeline::GoldenCase> cases = pipeline::loadGoldenManifest(args.dir);
  requireCases("golden check", args, cases);
  int bad = 0;
  size_t checked = 0;
  for (const pipeline::GoldenCase& c : cases) {
    if (!args.only.empty() &&
        std::find(args.only.begin(), args.only.end(), c.name) == args.only.end()) {
      continue;
    }
    ++checked;
    const pipeline::GoldenCheck r = pipeline::checkGolden(
        args.dir, c.name, pipeline::renderGoldenCase(c, args.threads), args.report_dir);
    if (r.status == pipeline::GoldenCheck::Status::Match) {
      if (!args.quiet) std::printf("ok       %s\n", c.name.c_str());
    } else {
      ++bad;
      std::fputs(r.summary().c_str(), stdout);
    }
  }
  if (!args.quiet || bad > 0) {
    if (checked == cases.size()) {
      std::printf("%zu golden cases, %d not matching\n", cases.size(), bad);
    } else {
      std::printf("%zu of %zu golden cases checked, %d not matching\n", checked, cases.size(), bad);
    }
  }
  return bad == 0 ? 0 : 1;
}

int runGoldenUpdate(const GoldenArgs& args) {
  if (!pipeline::goldenUpdateAllowed(args.force)) {
    throw InputError("golden update: refusing to rewrite goldens in CI (CI=true); use --force");
  }
  if (args.only.empty() && !args.all) {
    throw InputError("golden update: name the cases to rewrite with --only NAME, or --all");
  }
  const std::vector<pipeline::GoldenCase> cases = pipeline::loadGoldenManifest(args.dir);
  requireCases("golden update", args, cases);
  int changed = 0;
  for (const pipeline::GoldenCase& c : cases) {
    if (!args.all && std::find(args.only.begin(), args.only.end(), c.name) == args.only.end()) {
      continue;
    }
    const std::string changes = pipeline::writeGolden(
        args.dir, c.name, pipeline::renderGoldenCase(c, args.threads), c.recipe());
    if (changes.empty()) {
      if (!args.quiet) std::printf("unchanged %s\n", c.name.c_str());
    } else {
      ++changed;
      std::fputs(changes.c_str(), stdout);
    }
  }
  if (!args.quiet) std::printf("%d golden cases changed\n", changed);
  return 0;
}

}  // namespace cli
