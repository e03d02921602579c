#include "pipeline/stress/stability_curves.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "pipeline/frame/render.hpp"
#include "pipeline/io/atomic_file.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/reference/reference.hpp"
#include "pipeline/scene/input_error.hpp"

namespace pipeline {
namespace {

struct Truth {
  std::vector<float> v;
  std::vector<uint8_t> mask;
};

CurvePoint judge(const std::string& axis, double value, const std::string& config,
                 const std::vector<float>& v, const Truth& truth) {
  CurvePoint p;
  p.axis = axis;
  p.value = value;
  p.config = config;
  p.finished = true;
  for (float x : v)
    p.not_finite += std::isfinite(x) ? 0 : 1;
  const VisibilityMetrics m = compareVisibility(v, truth.v, truth.mask);
  p.receivers = m.receivers;
  p.penumbra = m.penumbra;
  return p;
}

Reference referenceOf(const Scene& scene, const CurveOptions& o) {
  ReferenceOptions ro;
  ro.samples = o.samples;
  ro.threads = o.threads;
  ro.cache_dir = o.cache_dir;
  return computeReference(scene, 0, o.size, o.size, ro);
}

// Every configuration, and the reference itself, on one transformed scene.
void curveColumn(const std::string& axis, double value, const Scene& scene,
                 const std::vector<StressConfig>& configs, const CurveOptions& o,
                 const Truth& truth, std::vector<CurvePoint>& out) {
  char label[64];
  std::snprintf(label, sizeof label, "%s %g", axis.c_str(), value);
  if (o.progress) o.progress(std::string(label) + ": reference");
  try {
    out.push_back(judge(axis, value, "reference", referenceOf(scene, o).visibility, truth));
  } catch (const std::exception& e) {
    out.push_back({axis, value, "reference", false, e.what(), 0, {}, {}, 0.0});
  }
  for (const StressConfig& c : configs) {
    if (o.progress) o.progress(std::string(label) + ": " + c.label());
    RenderOptions ro;
    ro.technique = c.technique;
    ro.overrides = c.set;
    ro.width = ro.height = o.size;
    ro.threads = o.threads;
    try {
      const RenderResult r = render(scene, ro);
      CurvePoint p =
          judge(axis, value, c.label(), surfaceValues(*r.visibility.at(0)).pixels, truth);
      p.seconds = r.seconds;
      out.push_back(p);
    } catch (const std::exception& e) {
      out.push_back({axis, value, c.label(), false, e.what(), 0, {}, {}, 0.0});
    }
  }
}

std::string valueText(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", v);
  return s;
}

void writeTable(std::ostream& md, const std::vector<CurvePoint>& points, const std::string& axis,
                const std::vector<double>& values, const std::vector<std::string>& configs) {
  md << "\n## Receivers RMSE against " << axis << "\n\n| configuration |";
  for (double v : values)
    md << " " << valueText(v) << " |";
  md << (axis == "scale" ? " leaves its floor below / above 1 |" : " leaves its floor at |")
     << "\n|---|";
  for (size_t i = 0; i < values.size(); ++i)
    md << "---:|";
  md << "---|\n";
  for (const std::string& c : configs) {
    md << "| `" << c << "` |";
    for (double v : values) {
      const CurvePoint* p = nullptr;
      for (const CurvePoint& q : points)
        if (q.axis == axis && q.config == c && q.value == v) p = &q;
      if (p == nullptr || !p->finished)
        md << " failed |";
      else if (p->not_finite > 0)
        md << " NaN |";
      else
        md << " " << formatFixed(p->receivers.rmse) << " |";
    }
    const auto text = [](double v) { return std::isnan(v) ? std::string("-") : valueText(v); };
    if (axis == "scale")
      md << " " << text(leavesFloorAt(points, c, axis, false)) << " / "
         << text(leavesFloorAt(points, c, axis, true)) << " |\n";
    else
      md << " " << text(leavesFloorAt(points, c, axis, true)) << " |\n";
  }
}

}  // namespace

std::vector<double> curveScales(bool quick) {
  if (quick) return {1e-3, 1.0, 1e6};
  return {1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6};
}

std::vector<double> curveOffsets(bool quick) {
  if (quick) return {0.0, 1e3, 1e7};
  return {0.0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7};
}

std::vector<CurvePoint> stabilityCurves(const std::vector<StressConfig>& configs,
                                        const CurveOptions& options) {
  const Scene base = makeStressCase("plate").scene;
  const Reference ref = referenceOf(base, options);
  const Truth truth{ref.visibility, ref.receiver};
  std::vector<CurvePoint> out;
  for (double s : curveScales(options.quick))
    curveColumn("scale", s, transformedScene(base, s, {}), configs, options, truth, out);
  for (double d : curveOffsets(options.quick))
    curveColumn("offset", d,
                transformedScene(base, 1.0, {d * kCurveOffsetX, d * kCurveOffsetY, 0.0}), configs,
                options, truth, out);
  return out;
}

double leavesFloorAt(const std::vector<CurvePoint>& points, const std::string& config,
                     const std::string& axis, bool upward) {
  const double base = axis == "scale" ? 1.0 : 0.0;
  std::vector<const CurvePoint*> walk;
  const CurvePoint* at_base = nullptr;
  for (const CurvePoint& p : points) {
    if (p.axis != axis || p.config != config) continue;
    if (p.value == base) at_base = &p;
    if (upward ? p.value > base : p.value < base) walk.push_back(&p);
  }
  if (at_base == nullptr || !at_base->finished) return std::numeric_limits<double>::quiet_NaN();
  std::sort(walk.begin(), walk.end(), [&](const CurvePoint* a, const CurvePoint* b) {
    return upward ? a->value < b->value : a->value > b->value;
  });
  const double e = at_base->receivers.rmse;
  const double limit = std::max(2.0 * e, e + 0.01);
  for (const CurvePoint* p : walk)
    if (!p->finished || p->not_finite > 0 || p->receivers.rmse > limit) return p->value;
  return std::numeric_limits<double>::quiet_NaN();
}

void writeCurves(const std::string& out_dir, const std::string& command,
                 const std::vector<CurvePoint>& points, const CurveOptions& options) {
  std::filesystem::create_directories(out_dir);
  std::ostringstream csv;
  csv << "axis,value,config,finished,not_finite,receivers_rmse,penumbra_rmse,max_abs,ms\n";
  nlohmann::json rows = nlohmann::json::array();
  std::vector<std::string> configs;
  for (const CurvePoint& p : points) {
    if (std::find(configs.begin(), configs.end(), p.config) == configs.end())
      configs.push_back(p.config);
    csv << p.axis << "," << valueText(p.value) << "," << p.config << "," << (p.finished ? 1 : 0)
        << "," << p.not_finite << "," << p.receivers.rmse << "," << p.penumbra.rmse << ","
        << p.receivers.max_abs << "," << p.seconds * 1e3 << "\n";
    nlohmann::json j = {
        {"axis", p.axis},         {"value", p.value},           {"config", p.config},
        {"finished", p.finished}, {"not_finite", p.not_finite}, {"ms", p.seconds * 1e3}};
    if (p.finished) {
      j["receivers"] = p.receivers.json();
      j["penumbra"] = p.penumbra.json();
    } else {
      j["failure"] = p.failure;
    }
    rows.push_back(j);
  }
  writeFileAtomically(out_dir + "/curves.csv", csv.str());
  const nlohmann::json doc = {{"command", command},
                              {"size", options.size},
                              {"reference_samples", options.samples},
                              {"points", rows}};
  writeFileAtomically(out_dir + "/curves.json", doc.dump(1) + "\n");
  std::ostringstream md;
  md << "# penumbra stability curves\n\n`" << command << "`: the `plate` stress case at "
     << options.size << " x " << options.size
     << ", every point judged against the reference of the untransformed scene (" << options.samples
     << " light samples); the `reference` row is Embree on the transformed scene. A configuration "
        "leaves its floor where its error passes max(2 e, e + 0.01), e its error at scale 1, "
        "offset 0.\n";
  writeTable(md, points, "scale", curveScales(options.quick), configs);
  writeTable(md, points, "offset", curveOffsets(options.quick), configs);
  writeFileAtomically(out_dir + "/curves.md", md.str());
}

}  // namespace pipeline
