// The outcome of a golden check run, case by case, in the forms a CI system
// reads: JSON (penumbra golden check --json) and JUnit XML (--junit FILE,
// what GitHub Actions, GitLab and Jenkins display as test results). Each case
// is a test: a mismatch, a missing or corrupt golden is a failure, a case
// that cannot render an error.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pipeline {

struct GoldenCaseResult {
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
  int failures() const;  // mismatch, missing, corrupt
  int errors() const;    // cannot-render
  nlohmann::json json() const;
  std::string junit() const;
};

// `text` with &, <, >, " and ' escaped, and control characters other than
// tab and newline dropped (XML 1.0 cannot hold them).
std::string xmlEscape(const std::string& text);

}  // namespace pipeline
