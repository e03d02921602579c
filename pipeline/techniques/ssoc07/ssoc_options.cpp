#include "pipeline/techniques/ssoc07/ssoc_options.hpp"

#include "shaders_cpp/ssoc07/ssoc_distortion.hpp"

namespace pipeline {

std::vector<ParamSpec> SsocOptions::specs() {
  std::vector<ParamSpec> p = cubeShadowMapParams();
  const std::vector<ParamSpec> own = {
      param::choice("map_format", {"rgba32f", "rgba16f"}, "rgba32f",
                    "the distortion maps' two colour targets (the paper's prototype: "
                    "GL_RGBA_FLOAT32)"),
      param::choice("maps", {"two", "one"}, "two",
                    "two distortion maps, inside and outside the hard shadow (the paper's "
                    "section 4), or one holding both sides"),
      param::choice("lookups", {"bilinear", "nearest"}, "bilinear",
                    "four evaluations at the nearest texels, filtered bilinearly (the "
                    "paper's prototype, section 5), or one at the nearest texel"),
      param::choice("light_disk", {"image_plane", "facing"}, "image_plane",
                    "the light in d_max: the paper's disk of radius r in the image plane "
                    "(exact on a face's axis), or the disk facing each point, r / sqrt(1 - "
                    "(n.u)^2 / (1 + |u|^2)) across the edge (up to sqrt(3) r at a face's corner)"),
      param::integer("chain", 1, shaders::kMaxSsocChain, 3,
                     "lookups through distorted points after the first (section 3.2.3)"),
      param::number("bias", 0.0, 10.0, 0.01,
                    "relative depth bias of the tests at distorted points: lit iff "
                    "p_z <= z_map (1 + bias) (the paper's \"rather large bias\", Figure 8; 0.01 "
                    "measured best of 0 to 0.2, bench/README.md)"),
      param::number("same_normal", -1.0, 1.0, 0.9,
                    "two texels belong to one region when their normals' dot product is at "
                    "least this..."),
      param::number("same_distance", 0.0, 64.0, 2.0,
                    "...and their silhouette points lie within this many texels along the "
                    "normal"),
      param::arithmetic("the same maps and chain per pixel on the CPU in double at the exact "
                        "surface points (the distortion maps rasterized in double, no format "
                        "rounding)")};
  p.insert(p.end(), own.begin(), own.end());
  return p;
}

SsocOptions SsocOptions::parse(const ParamValues& params) {
  SsocOptions o;
  o.maps = CubeShadowMapOptions::parse(params);
  o.map_format = params.choice("map_format") == "rgba16f" ? raster::ColorFormat::RGBA16F
                                                          : raster::ColorFormat::RGBA32F;
  o.one_map = params.choice("maps") == "one";
  o.bilinear = params.choice("lookups") == "bilinear";
  o.oblique = params.choice("light_disk") == "facing";
  o.chain = params.integer("chain");
  o.bias = params.number("bias");
  o.same_cos = params.number("same_normal");
  o.same_texels = params.number("same_distance");
  o.exact = params.choice("arithmetic") == "exact";
  return o;
}

}  // namespace pipeline
