// Rendering one technique in a test: its V on the receivers, and the sum of
// one of its counters over the frame's passes.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "pipeline/frame/render.hpp"
#include "pipeline/io/buffer_images.hpp"

namespace testing_support {

inline std::vector<float> renderTechniqueV(const pipeline::Scene& scene,
                                           const std::string& technique,
                                           const std::map<std::string, std::string>& set, int size,
                                           pipeline::RenderResult* keep = nullptr) {
  pipeline::RenderOptions o;
  o.technique = technique;
  o.width = o.height = size;
  o.overrides = set;
  pipeline::RenderResult r = pipeline::render(scene, o);
  std::vector<float> v = pipeline::surfaceValues(*r.visibility[0]).pixels;
  if (keep != nullptr) *keep = std::move(r);
  return v;
}

inline uint64_t techniqueCounter(const pipeline::RenderResult& r, const std::string& name) {
  uint64_t total = 0;
  for (const pipeline::PassRecord& p : r.passes)
    for (const auto& [n, v] : p.technique_counters)
      if (n == name) total += v;
  return total;
}

}  // namespace testing_support
