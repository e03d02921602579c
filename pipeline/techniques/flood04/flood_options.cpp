#include "pipeline/techniques/flood04/flood_options.hpp"

#include "pipeline/scene/input_error.hpp"
#include "raster/limits.hpp"

namespace pipeline {

std::vector<ParamSpec> FloodOptions::specs() {
  std::vector<ParamSpec> p = cubeShadowMapParams();
  const std::vector<ParamSpec> own = {
      param::choice("coverage", {"texture", "analytic"}, "texture",
                    "V from the line: the paper's 2D coverage texture indexed by where it meets "
                    "the light's plane (section 3.3), or the cap's area in float (a polynomial "
                    "atan2, no libm)"),
      param::integer("table_size", 4, 2048, 64, "texels per side of the coverage texture"),
      param::choice("table_format", {"r8", "r16", "r32f"}, "r8",
                    "the coverage texture's format: R8_UNORM, R16_UNORM or R32F"),
      param::choice("table_filter", {"bilinear", "nearest"}, "bilinear",
                    "the coverage texture's filter (bilinear: the device's sub-texel weights)"),
      param::choice("coords", {"rgba32f", "rgba16f"}, "rgba32f",
                    "the light-space coordinate buffers (shadow map, points, carried occluders)"),
      param::choice("v_format", {"rgba8", "r32f"}, "rgba8",
                    "the ping-pong V buffers: RGBA8_UNORM (1/255 steps) or R32F"),
      param::integer("passes", 1, 4096, 20,
                     "flood-fill passes at most (the paper's figures use 15 to 25)"),
      param::choice("stop", {"converged", "fixed"}, "converged",
                    "converged: stop after a pass in which no new line met the light; fixed: run "
                    "every pass"),
      param::flag("skip_unchanged", true,
                  "draw each flood pass only over the rectangle of the last pass's new pixels "
                  "and their ring (the only pixels that can change; off: full screen, the paper's "
                  "cost)"),
      param::integer("margin", 0, 4096, 8,
                     "pixels added on each side of the image (the enlarged frustum, section 3.2)"),
      param::flag("verify", true,
                  "boundary verification: a boundary pixel starts the flood only when its "
                  "occluding texel is a silhouette texel of the map (the paper's Figure 3)"),
      param::number("silhouette_gap", 0.0, 100.0, 0.05,
                    "a map texel is a silhouette texel when a neighbour is empty or farther from "
                    "the light by more than this fraction of its distance"),
      param::arithmetic("the same classification and flood per pixel on the CPU in double at the "
                        "exact surface points (no buffer rounding, the analytic cap)")};
  p.insert(p.end(), own.begin(), own.end());
  return p;
}

FloodOptions FloodOptions::parse(const ParamValues& params, int width, int height) {
  FloodOptions o;
  o.maps = CubeShadowMapOptions::parse(params);
  o.coords = params.choice("coords") == "rgba16f" ? raster::ColorFormat::RGBA16F
                                                  : raster::ColorFormat::RGBA32F;
  o.visibility = params.choice("v_format") == "r32f" ? raster::ColorFormat::R32F
                                                     : raster::ColorFormat::RGBA8_UNORM;
  o.table = params.choice("coverage") == "texture";
  o.table_size = params.integer("table_size");
  const std::string tf = params.choice("table_format");
  o.table_format = tf == "r32f"  ? raster::ColorFormat::R32F
                   : tf == "r16" ? raster::ColorFormat::R16_UNORM
                                 : raster::ColorFormat::R8_UNORM;
  o.table_bilinear = params.choice("table_filter") == "bilinear";
  o.passes = params.integer("passes");
  o.fixed = params.choice("stop") == "fixed";
  o.skip = params.boolean("skip_unchanged");
  o.margin = params.integer("margin");
  o.verify = params.boolean("verify");
  o.silhouette_gap = static_cast<float>(params.number("silhouette_gap"));
  o.exact = params.choice("arithmetic") == "exact";
  const int64_t w = width + 2 * int64_t{o.margin}, h = height + 2 * int64_t{o.margin};
  if (w > raster::kMaxSurfaceSize || h > raster::kMaxSurfaceSize) {
    throw InputError("flood04 margin " + std::to_string(o.margin) + ": the enlarged image " +
                     std::to_string(w) + "x" + std::to_string(h) + " is larger than " +
                     std::to_string(raster::kMaxSurfaceSize) + " on a side");
  }
  return o;
}

std::string floodStopNote(const FloodOptions& o, const std::vector<uint64_t>& new_per_pass) {
  const size_t ran = new_per_pass.size();
  if (o.fixed) return "fixed: " + std::to_string(o.passes) + " passes";
  if (ran < static_cast<size_t>(o.passes) || (ran > 0 && new_per_pass.back() == 0)) {
    return "converged: no new line met the light in pass " + std::to_string(ran);
  }
  return "the pass limit " + std::to_string(o.passes) + " was reached with " +
         std::to_string(new_per_pass.back()) + " new pixels in the last pass";
}

std::string floodPassList(const std::vector<uint64_t>& new_per_pass) {
  std::string s;
  for (size_t i = 0; i < new_per_pass.size(); ++i) {
    if (i) s += ", ";
    s += std::to_string(new_per_pass[i]);
  }
  return s.empty() ? "none" : s;
}

}  // namespace pipeline
