#include "pipeline/stress/stress_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pipeline/frame/render.hpp"
#include "pipeline/frame/technique.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/input_error.hpp"

namespace pipeline {
namespace {

const char* const kPaperTechniques[] = {"wedge02", "ssv03", "flood04", "ssoc07", "dcs08"};

bool isPaper(const std::string& id) {
  return std::find(std::begin(kPaperTechniques), std::end(kPaperTechniques), id) !=
         std::end(kPaperTechniques);
}

StressConfig twinOf(const StressConfig& c) {
  StressConfig t = c;
  t.set["arithmetic"] = "exact";
  return t;
}

// The paper techniques' variants the full run adds (each with its twin).
const std::vector<StressConfig>& paperVariants() {
  static const std::vector<StressConfig> v = {
      {"wedge02", {{"buffer", "float32"}}},    {"wedge02", {{"umbra", "hard"}}},
      {"ssv03", {{"program", "analytic"}}},    {"ssv03", {{"target", "float32"}}},
      {"ssv03", {{"overlap", "approximate"}}}, {"flood04", {{"coverage", "analytic"}}},
      {"ssoc07", {{"maps", "one"}}},           {"ssoc07", {{"lookups", "nearest"}}},
      {"dcs08", {{"coverage", "naive"}}},
  };
  return v;
}

const std::vector<StressConfig>& baselineVariants() {
  static const std::vector<StressConfig> v = {
      {"hard-sv", {{"mode", "zfail"}}},
      {"hard-sm", {{"format", "D32F"}}},
      {"accum", {{"method", "sm"}}},
      {"accum", {{"buffer", "rgba8"}}},
  };
  return v;
}

// Configurations whose V passes through an 8-bit UNORM target, whose
// conversion clamps with no count: the variant that keeps V in float.
std::optional<StressConfig> unclampedVariant(const StressConfig& c) {
  const auto is = [&](const char* key, const char* value, const char* fallback) {
    const auto it = c.set.find(key);
    return (it == c.set.end() ? std::string(fallback) : it->second) == value;
  };
  if (c.technique == "flood04" && !c.isTwin() && is("v_format", "rgba8", "rgba8")) {
    StressConfig f = c;
    f.set["v_format"] = "r32f";
    return f;
  }
  if (c.technique == "accum" && is("buffer", "rgba8", "float32")) {
    StressConfig f = c;
    f.set["buffer"] = "float32";
    return f;
  }
  return std::nullopt;
}

StressRow runRow(const StressCase& c, const StressConfig& config, const StressOptions& o,
                 const Reference& ref) {
  StressRow row;
  row.config = config;
  if (findTechnique(config.technique) == nullptr)
    throw InputError("stress: no technique '" + config.technique + "'");
  try {
    RenderOptions ro;
    ro.technique = config.technique;
    ro.overrides = config.set;
    ro.width = ro.height = o.size;
    ro.threads = o.threads;
    const RenderResult r = render(c.scene, ro);
    row.finished = true;
    row.seconds = r.seconds;
    row.v = surfaceValues(*r.visibility.at(0)).pixels;
    const UnclampedCounts u = unclampedCounts(config, r);
    row.range = u.check;
    row.below_zero = u.below_zero;
    row.above_one = u.above_one;
    row.not_finite = u.not_finite;
    row.v_min = u.v_min;
    row.v_max = u.v_max;
    if (const std::optional<StressConfig> f = unclampedVariant(config))
      row.range_variant = f->label();
    row.error = compareVisibility(row.v, ref.visibility, ref.receiver);
  } catch (const InputError& e) {
    row.failure = std::string("refused the scene: ") + e.what();
  } catch (const std::exception& e) {
    row.failure = std::string("threw: ") + e.what();
  }
  return row;
}

std::string count(uint64_t n, const char* what) {
  return std::to_string(n) + " pixel" + (n == 1 ? "" : "s") + " " + what;
}

const StressRow* findRow(const std::vector<StressRow>& rows, const std::string& label) {
  for (const StressRow& r : rows)
    if (r.config.label() == label) return &r;
  return nullptr;
}

// A broken invariant, or "" when every invariant holds.
std::string brokenInvariant(const StressRow& r) {
  if (!r.finished) return r.failure;
  if (r.not_finite > 0) return count(r.not_finite, "of V not finite");
  if (r.range == RangeCheck::Buffer && r.below_zero + r.above_one > 0)
    return count(r.below_zero, "below 0") + " and " + count(r.above_one, "above 1") +
           " in V, which nothing clamps";
  return "";
}

void classify(StressRow& r, const StressCaseResult& result, const StressCaseResult* control) {
  const std::vector<StressRow>& rows = result.rows;
  const std::string bug = brokenInvariant(r);
  if (!bug.empty()) {
    r.verdict = Verdict::Bug;
    r.why = bug;
    return;
  }
  const StressRow* twin = nullptr;
  if (isPaper(r.config.technique) && !r.config.isTwin()) {
    twin = findRow(rows, twinOf(r.config).label());
    if (twin != nullptr && !twin->finished) twin = nullptr;
  }
  const double rmse = r.error.receivers.rmse;
  const StressRow* floor_row =
      control != nullptr ? findRow(control->rows, r.config.label()) : nullptr;
  const double floor =
      floor_row != nullptr && floor_row->finished ? floor_row->error.receivers.rmse : rmse;
  r.control_rmse = floor;
  const bool elevated = rmse > std::max(2.0 * floor, floor + 0.02);
  std::string clamp_note;
  bool clamp_precision = false;
  if (r.range == RangeCheck::Counters && r.below_zero + r.above_one > 0) {
    clamp_note = "V before its clamp: " + count(r.below_zero, "below 0") + ", " +
                 count(r.above_one, "above 1");
    if (twin != nullptr) {
      const bool twin_too = twin->below_zero + twin->above_one > 0;
      clamp_precision = !twin_too;
      clamp_note += twin_too ? " (the exact twin's too: the algorithm's)"
                             : " (the exact twin's not: the formats')";
    }
  }
  if (twin != nullptr) {
    r.precision = compareVisibility(r.v, twin->v, result.mask, result.reference);
    r.algorithm = twin->error;
  }
  std::string why = "receivers RMSE " + formatFixed(rmse) + " (control " + formatFixed(floor) + ")";
  if (!elevated) {
    r.verdict = clamp_note.empty() ? Verdict::Fine
                                   : (clamp_precision ? Verdict::Precision : Verdict::Algorithm);
  } else if (twin != nullptr) {
    const double algorithm = twin->error.receivers.rmse;
    const double precision = r.precision->receivers.rmse;
    why += "; against the twin " + formatFixed(precision) + ", the twin's own " +
           formatFixed(algorithm);
    r.verdict = precision > algorithm ? Verdict::Precision : Verdict::Algorithm;
  } else {
    r.verdict = Verdict::Algorithm;
  }
  r.why = clamp_note.empty() ? why : why + "; " + clamp_note;
}

}  // namespace

UnclampedCounts unclampedCounts(const StressConfig& config, const RenderResult& result) {
  const Technique* t = findTechnique(config.technique);
  const std::vector<ClampCounter> clamps =
      t != nullptr ? t->clampCounters() : std::vector<ClampCounter>{};
  UnclampedCounts u;
  u.check = clamps.empty() ? RangeCheck::Buffer : RangeCheck::Counters;
  if (unclampedVariant(config)) u.check = RangeCheck::Format;
  u.v_min = 1.0f;
  u.v_max = 0.0f;
  for (const auto& surface : result.visibility) {
    for (float v : surfaceValues(*surface).pixels) {
      if (!std::isfinite(v)) {
        ++u.not_finite;
        continue;
      }
      u.v_min = std::min(u.v_min, v);
      u.v_max = std::max(u.v_max, v);
      u.below_zero += v < 0.0f ? 1 : 0;
      u.above_one += v > 1.0f ? 1 : 0;
    }
  }
  for (const PassRecord& p : result.passes) {
    for (const auto& [name, n] : p.technique_counters) {
      for (const ClampCounter& c : clamps) {
        if (c.name != name) continue;
        if (c.finds == ClampCounter::Finds::BelowZero) u.below_zero += n;
        if (c.finds == ClampCounter::Finds::AboveOne) u.above_one += n;
        if (c.finds == ClampCounter::Finds::NotFinite) u.not_finite += n;
      }
    }
  }
  return u;
}

std::string formatFixed(double x, int digits) {
  char s[32];
  std::snprintf(s, sizeof s, "%.*f", digits, x);
  return s;
}

std::string StressConfig::label() const {
  std::string s = technique;
  for (const auto& [k, v] : set)
    s.append(" ").append(k).append("=").append(v);
  return s;
}

bool StressConfig::isTwin() const {
  const auto it = set.find("arithmetic");
  return it != set.end() && it->second == "exact";
}

std::vector<StressConfig> stressConfigs(bool quick) {
  std::vector<StressConfig> out;
  for (const auto& t : techniques()) {
    const std::string id = t->info().id;
    out.push_back({id, {}});
    if (isPaper(id)) out.push_back(twinOf({id, {}}));
    if (id == "flood04") out.push_back({id, {{"v_format", "r32f"}}});
  }
  if (quick) return out;
  for (const StressConfig& c : baselineVariants())
    out.push_back(c);
  for (const StressConfig& c : paperVariants()) {
    out.push_back(c);
    out.push_back(twinOf(c));
  }
  return out;
}

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Fine:
      return "fine";
    case Verdict::Algorithm:
      return "algorithm";
    case Verdict::Precision:
      return "precision";
    case Verdict::Bug:
      return "bug";
  }
  return "?";
}

bool StressCaseResult::hasBug() const {
  return std::any_of(rows.begin(), rows.end(),
                     [](const StressRow& r) { return r.verdict == Verdict::Bug; });
}

StressCaseResult runStressCase(const StressCase& c, const std::vector<StressConfig>& configs,
                               const StressOptions& options, const StressCaseResult* control) {
  StressCaseResult result;
  result.info = {c.name, c.intent, c.quick};
  result.width = result.height = options.size;
  result.triangles = c.scene.triangleCount();
  if (options.progress) options.progress(c.name + ": reference");
  ReferenceOptions ro;
  ro.samples = options.samples;
  ro.threads = options.threads;
  ro.cache_dir = options.cache_dir;
  const Reference ref = computeReference(c.scene, 0, options.size, options.size, ro);
  result.reference = ref.visibility;
  result.mask = ref.receiver;
  for (const StressConfig& config : configs) {
    if (options.progress) options.progress(c.name + ": " + config.label());
    result.rows.push_back(runRow(c, config, options, ref));
  }
  for (StressRow& r : result.rows)
    classify(r, result, control);
  return result;
}

}  // namespace pipeline
