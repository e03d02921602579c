// The stress suite's run: every case (stress_cases.hpp) through every
// technique configuration, each checked for what must hold whatever the
// scene — the render finishes, V is finite and in [0, 1] before any final
// clamp (the technique's clamp counters, technique.hpp, or the buffer itself
// where nothing clamps) — and judged against the Embree reference. What a
// configuration gets wrong is classified: a bug (an invariant broken), the
// algorithm's own approximation (its exact twin is as far from the reference:
// the paper's artifact), or a precision limit (the emulated formats put it
// there, not the algorithm).
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/frame/render.hpp"
#include "pipeline/reference/metrics.hpp"
#include "pipeline/stress/stress_cases.hpp"

namespace pipeline {

struct StressConfig {
  std::string technique;
  std::map<std::string, std::string> set;
  std::string label() const;  // "ssv03 program=analytic"
  bool isTwin() const;        // arithmetic=exact
};

// Every technique's default and, for the paper techniques, its exact twin;
// the full run adds each paper technique's main variants and theirs, and
// the baselines' other methods.
std::vector<StressConfig> stressConfigs(bool quick);

struct StressOptions {
  int size = 128;     // frames are size x size
  int samples = 256;  // the reference's light samples
  int threads = 0;
  std::string cache_dir;  // the reference cache ("" = none)
  std::function<void(const std::string& what)> progress;
};

// How a row's V before the clamp was seen.
enum class RangeCheck {
  Buffer,    // nothing clamps: V as written
  Counters,  // the technique's clamp counters
  Format,    // an 8-bit UNORM target clamps uncounted: seen in range_variant's row
};

// V before any final clamp, over every light's buffer: counted in the
// buffer where nothing clamps, plus the clamp counters where the technique
// clamps (Format: only the buffer, which the format already forced into
// [0, 1]; the float variant's row is the check). v_min and v_max: the
// buffer's finite values.
struct UnclampedCounts {
  RangeCheck check = RangeCheck::Buffer;
  uint64_t below_zero = 0, above_one = 0, not_finite = 0;
  float v_min = 0.0f, v_max = 0.0f;
};
UnclampedCounts unclampedCounts(const StressConfig& config, const RenderResult& result);

// x with `digits` decimals ("0.0420"): the report's and the verdicts' numbers.
std::string formatFixed(double x, int digits = 4);

enum class Verdict { Fine, Algorithm, Precision, Bug };
const char* verdictName(Verdict v);

struct StressRow {
  StressConfig config;
  bool finished = false;
  std::string failure;  // why it did not finish
  double seconds = 0.0;
  RangeCheck range = RangeCheck::Buffer;
  std::string range_variant;  // Format: the configuration that keeps V in float
  uint64_t pixels = 0;        // receiver pixels judged
  uint64_t below_zero = 0, above_one = 0, not_finite = 0;  // V before the clamp
  float v_min = 0.0f, v_max = 0.0f;                        // V as written, finite values
  VisibilityMetrics error;                                 // against the reference
  double control_rmse = 0.0;  // the same configuration's receivers RMSE on the control
  std::optional<VisibilityMetrics> precision, algorithm;  // against the twin; the twin's
  Verdict verdict = Verdict::Fine;
  std::string why;
  std::vector<float> v;  // the first light's V (the contact sheet)
};

struct StressCaseResult {
  StressCaseInfo info;
  int width = 0, height = 0;
  size_t triangles = 0;
  std::vector<float> reference;
  std::vector<uint8_t> mask;
  std::vector<StressRow> rows;
  bool hasBug() const;
};

// `control`: the control case's result (its rows' errors are each
// configuration's floor; null when the case is the control itself).
StressCaseResult runStressCase(const StressCase& c, const std::vector<StressConfig>& configs,
                               const StressOptions& options, const StressCaseResult* control);

}  // namespace pipeline
