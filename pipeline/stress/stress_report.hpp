// The stress suite's report: stress.json (every row with its counts,
// errors and verdict), report.md (a verdict matrix of cases by
// configuration, then per case its intent, its contact sheet and its table)
// and sheets/CASE.png (the reference's V, each configuration's V, and below
// each the signed error against the reference). Written atomically.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/stress/stress_run.hpp"

namespace pipeline {

nlohmann::json stressJson(const StressCaseResult& r);

struct StressRunInfo {
  std::string command;  // how the run was started, for the report's head
  int size = 0, samples = 0, threads = 0;
  bool quick = false;
};

// Writes OUT/stress.json, OUT/report.md and OUT/sheets/*.png (sheets only
// when `sheets`: they need the label font).
void writeStressReport(const std::string& out_dir, const StressRunInfo& info,
                       const std::vector<StressCaseResult>& results, bool sheets);

}  // namespace pipeline
