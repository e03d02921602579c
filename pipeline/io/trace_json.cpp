#include "pipeline/io/trace_json.hpp"

#include "pipeline/frame/build_info.hpp"

#include <string>

namespace pipeline {

nlohmann::json traceJson(const raster::PixelTrace& trace) {
  nlohmann::json frags = nlohmann::json::array();
  for (const raster::TracedFragment& f : trace.fragments()) {
    nlohmann::json j = {
        {"pass", f.pass},
        {"light", f.light < 0 ? nlohmann::json(nullptr) : nlohmann::json(f.light)},
        {"object", f.object.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.object)},
        {"draw", f.draw},
        {"primitive", f.primitive},
        {"front_facing", f.front_facing},
        {"depth", f.z},
        {"fate", raster::fateName(f.fate)}};
    if (f.has_depth_stencil) {
      j["depth_key_before"] = f.depth_before;
      j["depth_key_after"] = f.depth_after;
      j["stencil_before"] = f.stencil_before;
      j["stencil_after"] = f.stencil_after;
    }
    if (f.shaded) {
      nlohmann::json outs = nlohmann::json::array();
      for (int t = 0; t < f.outputs; ++t) {
        const glm::vec4& c = f.color[t];
        const glm::ivec4& i = f.icolor[t];
        outs.push_back({{"color", {c.r, c.g, c.b, c.a}}, {"integer", {i.x, i.y, i.z, i.w}}});
      }
      j["outputs"] = outs;
    }
    nlohmann::json targets = nlohmann::json::array();
    for (const raster::TracedTarget& t : f.targets) {
      const int ch = raster::formatInfo(t.format).channels;
      nlohmann::json before = nlohmann::json::array(), after = nlohmann::json::array();
      for (int c = 0; c < ch; ++c) {
        before.push_back(t.before[c]);
        after.push_back(t.after[c]);
      }
      targets.push_back({{"target", t.index},
                         {"format", raster::formatInfo(t.format).name},
                         {"before", before},
                         {"after", after},
                         {"flags", std::string(t.flags.begin(), t.flags.begin() + ch)}});
    }
    if (!targets.empty()) j["targets"] = targets;
    frags.push_back(j);
  }
  return {{"penumbra", buildInfoJson()}, {"pixel", {trace.x(), trace.y()}}, {"fragments", frags}};
}

}  // namespace pipeline
