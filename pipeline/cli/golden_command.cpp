// penumbra golden check DIR / update DIR: the golden cases of DIR/manifest.json
// rendered and compared with (check) or written to (update) their goldens.
// check: every selected case runs; exit 0 when every golden matches, 1
// otherwise (a case that cannot render is a failure naming it), each
// problem on a line; difference images under --report. update: only the
// cases named with --only (or --all), all rendered before anything is
// written; prints what changed; refused when CI=true unless --force.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <utility>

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

bool selected(const GoldenArgs& args, const pipeline::GoldenCase& c) {
  return args.all || args.only.empty() ||
         std::find(args.only.begin(), args.only.end(), c.name) != args.only.end();
}

// Every selected case runs and is reported, one that cannot render (a
// parameter its technique lacks, a scene it cannot use) as a failure naming
// the case; exit 1 when any case failed.
int runGoldenCheck(const GoldenArgs& args) {
  const std::vector<pipeline::GoldenCase> cases = pipeline::loadGoldenManifest(args.dir);
  requireCases("golden check", args, cases);
  int bad = 0, unrunnable = 0;
  size_t checked = 0;
  for (const pipeline::GoldenCase& c : cases) {
    if (!selected(args, c)) continue;
    ++checked;
    std::vector<pipeline::GoldenBuffer> buffers;
    try {
      buffers = pipeline::renderGoldenCase(c, args.threads);
    } catch (const std::exception& e) {
      ++unrunnable;
      std::printf("FAILED   %s: cannot render: %s\n", c.name.c_str(), e.what());
      continue;
    }
    const pipeline::GoldenCheck r =
        pipeline::checkGolden(args.dir, c.name, buffers, args.report_dir);
    if (r.status == pipeline::GoldenCheck::Status::Match) {
      if (!args.quiet) std::printf("ok       %s\n", c.name.c_str());
    } else {
      ++bad;
      std::fputs(r.summary().c_str(), stdout);
    }
  }
  if (!args.quiet || bad + unrunnable > 0) {
    if (checked == cases.size()) {
      std::printf("%zu golden cases, %d not matching", cases.size(), bad);
    } else {
      std::printf("%zu of %zu golden cases checked, %d not matching", checked, cases.size(), bad);
    }
    std::printf(unrunnable > 0 ? ", %d could not render\n" : "\n", unrunnable);
  }
  return bad + unrunnable == 0 ? 0 : 1;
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

}  // namespace cli
