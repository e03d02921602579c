// The outcome of a golden check run, case by case, in the forms a CI system
// reads: JSON (penumbra golden check --json) and JUnit XML (--junit FILE,
// what GitHub Actions, GitLab and Jenkins display as test results). Each case
// is a test: a mismatch, a missing or corrupt golden is a failure, a case
// that cannot render an error. A run may check one shard of the cases
// (golden check --shard i/n); `mergeGoldenReports` joins the shards' JSON
// reports into the whole run's.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pipeline {

struct GoldenCaseResult {
  size_t index = 0;  // the case's place in the manifest
  std::string name;
  std::string status;  // "ok", "mismatch", "missing", "corrupt", "cannot-render"
  std::vector<std::string> messages;
  double seconds = 0.0;
  bool passed() const { return status == "ok"; }
};

struct GoldenReport {
  std::string dir;            // the golden folder
  size_t manifest_cases = 0;  // all the manifest's cases (the run may check fewer)
  std::vector<GoldenCaseResult> cases;
  // Goldens in the folder that no manifest case names (golden prune removes
  // them): a warning, not a failure.
  std::vector<std::string> stale;
  int shard = 0, shards = 1;  // the slice checked: cases whose index % shards == shard
  // A merge's shards that no report gave (their cases unchecked: a failure).
  std::vector<int> missing_shards;
  int failures() const;  // mismatch, missing, corrupt
  int errors() const;    // cannot-render
  nlohmann::json json() const;
  std::string junit() const;
  // The report `json()` wrote; InputError naming `where` if it is not one.
  static GoldenReport fromJson(const nlohmann::json& j, const std::string& where);
};

// The shards' reports of one golden folder joined, cases in manifest order.
// InputError when they are of different folders or manifests, split
// differently, or when a shard (or a case) comes twice; shards that none
// gives are listed in missing_shards.
GoldenReport mergeGoldenReports(const std::vector<GoldenReport>& parts,
                                const std::vector<std::string>& where);

// `text` with &, <, >, " and ' escaped, and control characters other than
// tab and newline dropped (XML 1.0 cannot hold them).
std::string xmlEscape(const std::string& text);

}  // namespace pipeline
