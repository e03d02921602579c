#include "pipeline/stress/stress_report.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "pipeline/io/atomic_file.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/io/sheet_labels.hpp"

namespace pipeline {
namespace {

const char* rangeName(RangeCheck r) {
  switch (r) {
    case RangeCheck::Buffer:
      return "buffer";
    case RangeCheck::Counters:
      return "clamp counters";
    case RangeCheck::Format:
      return "format";
  }
  return "?";
}

nlohmann::json rowJson(const StressRow& r) {
  nlohmann::json j = {
      {"config", r.config.label()}, {"technique", r.config.technique},   {"set", r.config.set},
      {"finished", r.finished},     {"verdict", verdictName(r.verdict)}, {"why", r.why}};
  if (!r.finished) return j;
  j["seconds"] = r.seconds;
  j["range_check"] = rangeName(r.range);
  if (!r.range_variant.empty()) j["range_seen_in"] = r.range_variant;
  j["before_clamp"] = {
      {"below_zero", r.below_zero}, {"above_one", r.above_one}, {"not_finite", r.not_finite}};
  j["v_min"] = r.v_min;
  j["v_max"] = r.v_max;
  j["error"] = r.error.json();
  j["control_rmse"] = r.control_rmse;
  if (r.precision) j["precision"] = r.precision->json();
  if (r.algorithm) j["algorithm"] = r.algorithm->json();
  return j;
}

// V in grey (NaN red), row 0 at the top.
Image8 visibilityImage(const std::vector<float>& v, int w, int h) {
  Image8 img{w, h, 3, std::vector<uint8_t>(static_cast<size_t>(w) * h * 3)};
  for (size_t i = 0; i < v.size() && i * 3 < img.pixels.size(); ++i) {
    const float x = v[i];
    const bool bad = !std::isfinite(x);
    const auto g = static_cast<uint8_t>(bad ? 0 : std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f));
    img.pixels[3 * i] = bad ? 255 : g;
    img.pixels[3 * i + 1] = g;
    img.pixels[3 * i + 2] = g;
  }
  return img;
}

Image8 errorImage(const std::vector<float>& v, const StressCaseResult& r) {
  ImageF d{r.width, r.height, 1, std::vector<float>(v.size(), 0.0f)};
  for (size_t i = 0; i < v.size(); ++i)
    d.pixels[i] = r.mask[i] != 0 ? v[i] - r.reference[i] : 0.0f;
  return heatMap(d, 0, -0.5f, 0.5f, true);
}

void writeSheet(const std::string& path, const StressCaseResult& r) {
  std::vector<Image8> top{visibilityImage(r.reference, r.width, r.height)};
  std::vector<Image8> bottom{errorImage(r.reference, r)};
  SheetLabels labels{{"ref"}, {"V", "V - ref\n(+-0.5)"}};
  const Image8 blank{r.width, r.height, 3,
                     std::vector<uint8_t>(static_cast<size_t>(r.width) * r.height * 3, 40)};
  for (size_t i = 0; i < r.rows.size(); ++i) {
    const StressRow& row = r.rows[i];
    top.push_back(row.finished ? visibilityImage(row.v, r.width, r.height) : blank);
    bottom.push_back(row.finished ? errorImage(row.v, r) : blank);
    labels.columns.push_back("#" + std::to_string(i + 1));
  }
  const int columns = static_cast<int>(top.size());
  top.insert(top.end(), bottom.begin(), bottom.end());
  const std::optional<Image8> sheet = labeledContactSheet(top, columns, labels);
  writePng(path, sheet ? *sheet : contactSheet(top, columns));
}

std::string cell(const StressRow& r) {
  switch (r.verdict) {
    case Verdict::Fine:
      return "ok";
    case Verdict::Algorithm:
      return "alg";
    case Verdict::Precision:
      return "**prec**";
    case Verdict::Bug:
      return "**BUG**";
  }
  return "?";
}

void writeMatrix(std::ostream& md, const std::vector<StressCaseResult>& results) {
  if (results.empty()) return;
  md << "| case | triangles |";
  for (size_t i = 0; i < results[0].rows.size(); ++i)
    md << " #" << i + 1 << " |";
  md << "\n|---|---:|";
  for (size_t i = 0; i < results[0].rows.size(); ++i)
    md << ":-:|";
  md << "\n";
  for (const StressCaseResult& r : results) {
    md << "| " << r.info.name << " | " << r.triangles << " |";
    for (const StressRow& row : r.rows)
      md << " " << cell(row) << " |";
    md << "\n";
  }
  md << "\nColumns:";
  for (size_t i = 0; i < results[0].rows.size(); ++i)
    md << (i ? "," : "") << " #" << i + 1 << " `" << results[0].rows[i].config.label() << "`";
  md << ".\n";
}

// Per case, each technique with a row that is not fine: how many of its
// configurations the algorithm and the formats account for, and the
// default's error beside the control's (the list of artifacts the run
// classified, one line a technique).
void writeArtifacts(std::ostream& md, const std::vector<StressCaseResult>& results) {
  md << "\n## Artifacts by case\n\nEach technique whose rows are not all ok: its "
        "configurations judged alg and prec, and its first configuration's receivers RMSE "
        "(the control's in brackets).\n";
  for (const StressCaseResult& r : results) {
    std::vector<std::string> order;
    std::map<std::string, std::array<int, 3>> counts;  // alg, prec, configurations
    std::map<std::string, const StressRow*> first;
    for (const StressRow& row : r.rows) {
      const std::string& t = row.config.technique;
      if (!counts.contains(t)) {
        order.push_back(t);
        first[t] = &row;
      }
      std::array<int, 3>& c = counts[t];
      c[0] += row.verdict == Verdict::Algorithm;
      c[1] += row.verdict == Verdict::Precision;
      c[2] += 1;
    }
    std::ostringstream lines;
    for (const std::string& t : order) {
      const std::array<int, 3>& c = counts[t];
      if (c[0] + c[1] == 0) continue;
      const StressRow& row = *first[t];
      lines << "- `" << t << "`: alg " << c[0] << "/" << c[2] << ", prec " << c[1] << "/" << c[2];
      if (row.finished) {
        lines << "; `" << row.config.label() << "` " << formatFixed(row.error.receivers.rmse)
              << " (" << formatFixed(row.control_rmse) << ")";
        if (row.algorithm) lines << ", its twin " << formatFixed(row.algorithm->receivers.rmse);
      }
      lines << "\n";
    }
    if (!lines.str().empty()) md << "\n**" << r.info.name << "**\n\n" << lines.str();
  }
}

void writeCase(std::ostream& md, const StressCaseResult& r, bool sheets) {
  md << "\n## " << r.info.name << "\n\n" << r.info.intent << ".\n\n";
  if (sheets) md << "![" << r.info.name << "](sheets/" << r.info.name << ".png)\n\n";
  md << "| # | configuration | verdict | V range | below 0 | above 1 | not finite | receivers RMSE "
        "| penumbra RMSE | precision | algorithm | ms | why |\n"
     << "|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (size_t i = 0; i < r.rows.size(); ++i) {
    const StressRow& row = r.rows[i];
    md << "| " << i + 1 << " | `" << row.config.label() << "` | " << verdictName(row.verdict)
       << " | ";
    if (!row.finished) {
      md << "- | - | - | - | - | - | - | - | - | " << row.why << " |\n";
      continue;
    }
    const std::string seen = row.range == RangeCheck::Format
                                 ? "format (see `" + row.range_variant + "`)"
                                 : rangeName(row.range);
    md << "[" << formatFixed(row.v_min, 3) << ", " << formatFixed(row.v_max, 3) << "] by " << seen
       << " | " << row.below_zero << " | " << row.above_one << " | " << row.not_finite << " | "
       << formatFixed(row.error.receivers.rmse) << " | " << formatFixed(row.error.penumbra.rmse)
       << " | " << (row.precision ? formatFixed(row.precision->receivers.rmse) : "-") << " | "
       << (row.algorithm ? formatFixed(row.algorithm->receivers.rmse) : "-") << " | "
       << formatFixed(row.seconds * 1e3, 1) << " | " << row.why << " |\n";
  }
}

}  // namespace

nlohmann::json stressJson(const StressCaseResult& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const StressRow& row : r.rows)
    rows.push_back(rowJson(row));
  return {{"case", r.info.name},
          {"intent", r.info.intent},
          {"quick", r.info.quick},
          {"size", {r.width, r.height}},
          {"triangles", r.triangles},
          {"bug", r.hasBug()},
          {"rows", rows}};
}

void writeStressReport(const std::string& out_dir, const StressRunInfo& info,
                       const std::vector<StressCaseResult>& results, bool sheets) {
  std::filesystem::create_directories(out_dir);
  nlohmann::json cases = nlohmann::json::array();
  size_t bugs = 0;
  for (const StressCaseResult& r : results) {
    cases.push_back(stressJson(r));
    for (const StressRow& row : r.rows)
      bugs += row.verdict == Verdict::Bug ? 1 : 0;
  }
  const nlohmann::json doc = {
      {"command", info.command}, {"size", info.size},   {"reference_samples", info.samples},
      {"threads", info.threads}, {"quick", info.quick}, {"bugs", bugs},
      {"cases", cases}};
  const std::string text = doc.dump(1) + "\n";
  writeFileAtomically(out_dir + "/stress.json", text);
  if (sheets) {
    std::filesystem::create_directories(out_dir + "/sheets");
    for (const StressCaseResult& r : results)
      writeSheet(out_dir + "/sheets/" + r.info.name + ".png", r);
  }
  std::ostringstream md;
  md << "# penumbra stress report\n\n`" << info.command << "`: " << results.size() << " cases at "
     << info.size << " x " << info.size << ", the reference at " << info.samples
     << " light samples, " << bugs << " bug" << (bugs == 1 ? "" : "s")
     << ". Verdicts: ok (as on the control case, V in range), alg (the algorithm's own "
        "approximation: its exact twin is as far off, or a baseline), prec (the emulated formats' "
        "doing: the twin is closer), BUG (an invariant broken).\n\n";
  writeMatrix(md, results);
  writeArtifacts(md, results);
  for (const StressCaseResult& r : results)
    writeCase(md, r, sheets);
  const std::string report = md.str();
  writeFileAtomically(out_dir + "/report.md", report);
}

}  // namespace pipeline
