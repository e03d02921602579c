#include "pipeline/techniques/wedge02/wedge02.hpp"

#include <atomic>
#include <cmath>
#include <memory>
#include <optional>

#include <glm/geometric.hpp>

#include "pipeline/geometry/deterministic_math.hpp"
#include "pipeline/geometry/light_samples.hpp"
#include "pipeline/geometry/wedge_bounds.hpp"
#include "pipeline/passes/pass_states.hpp"
#include "pipeline/passes/receivers.hpp"
#include "pipeline/passes/shadow_volumes.hpp"
#include "pipeline/scene/camera.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/techniques/wedge02/penumbra_wedges.hpp"
#include "pipeline/techniques/wedge02/wedge02_exact.hpp"
#include "pipeline/techniques/wedge02/wedge_constants.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/copy.hpp"
#include "shaders_cpp/wedge02/penumbra_wedge.hpp"

namespace pipeline {

const TechniqueInfo& PenumbraWedges2002::info() const {
  static const TechniqueInfo kInfo{
      "wedge02",
      "penumbra wedges into a signed 16-bit light-intensity buffer",
      "Akenine-Moller & Assarsson, Approximate Soft Shadows on Arbitrary Surfaces using Penumbra "
      "Wedges, EGWR 2002",
      {param::integer("k", 1, 32767, 255, "LI units for full light (the buffer's clear)"),
       param::choice(
           "buffer", {"r16", "r8", "float32"}, "r16",
           "LI buffer: R16_SINT, each fragment rounded (the paper's); R8_SINT, the 8-bit "
           "stencil-width buffer the paper mentions (k <= 127); or float32 unrounded (exact)"),
       param::choice("falloff", {"linear", "smooth"}, "linear",
                     "s as interpolated, or the sinusoid approximation 3s^2 - 2s^3"),
       param::choice("eq3", {"single", "three"}, "single",
                     "eq. 3's divisions: single, over its least common denominator (section 4.2: "
                     "the paper's program, one per evaluation); three, sl, sr and s each divided"),
       param::flag("skip_shared_sides", true,
                   "on a side plane shared with the next wedge use s = 0 (they cancel) instead of "
                   "evaluating"),
       param::choice(
           "umbra", {"wedges", "hard"}, "wedges",
           "hard: LI starts from the hard shadow volume and each wedge adds its difference from "
           "its quad; wedges: LI starts at k and the wedges carry the umbra too"),
       param::choice("sides", {"paper", "light", "independent"}, "paper",
                     "side planes: shared, the paper's (front/front and back/back lines); shared, "
                     "through the vertex and the light centre (holding the averaged quad normals); "
                     "or one per wedge end"),
       param::flag(
           "zmax_culling", true,
           "reject whole 8x8 blocks of wedge fragments behind the receivers (hierarchical depth)"),
       param::number("parallel_degrees", 0.0, 45.0, 1.0,
                     "drop silhouette edges within this angle of the direction to the light"),
       param::integer("acute_wedges", 0, 16, 0,
                      "extra wedges at each silhouette vertex sharper than acute_degrees (the "
                      "paper's Figure 7; 0: none)"),
       param::number(
           "acute_degrees", 1.0, 179.0, 60.0,
           "a silhouette vertex is acute below this interior angle, as the light sees it"),
       param::integer("fill_refused", 0, 16, 0,
                      "extra wedges at each joint whose shared side plane was refused (a sharp "
                      "zig-zag turn: its two own planes leave a gap, the lit streaks); 0: none"),
       param::flag("connect_parallel", true,
                   "join a dropped edge's neighbours at its end nearer the light (else their ends "
                   "stay open)"),
       param::arithmetic("the same wedges and program per pixel on the CPU in double (no LI "
                         "rounding or buffer)")}};
  return kInfo;
}

namespace {

template <bool kInteger>
void drawWedges(VisibilityPass& pass, const std::vector<std::vector<PenumbraWedge>>& wedges,
                const shaders::WedgeProgramSettings& settings, const raster::Texture& depth,
                const WedgeBounds& bounds, bool zmax_culling, raster::ColorSurface& li) {
  const glm::dvec3 eye = pass.scene.camera.eye;
  uint64_t eye_inside = 0;
  raster::PipelineState state =
      additiveFacesPass(raster::CompareFunc::Less, raster::CullMode::Back);
  state.depth_stencil.hierarchical_depth = zmax_culling;
  // A wedge holding the eye has no front face before the receivers: its
  // back faces cover every pixel whose ray runs through it.
  raster::PipelineState inside = state;
  inside.rasterizer.cull = raster::CullMode::Front;
  inside.depth_stencil.depth_test = false;
  raster::Framebuffer fb = pass.framebuffer;
  fb.color[0] = &li;
  size_t count = 0;
  for (const auto& list : wedges)
    count += list.size();
  // Everything a batched draw refers to must stay put until submitBatch().
  std::vector<shaders::WedgeConstants> constants;
  std::vector<std::vector<glm::vec4>> clip;
  std::vector<shaders::PenumbraWedgeProgram<kInteger>> programs;
  const auto counts = std::make_unique<std::atomic<uint64_t>[]>(count * shaders::kWedgeCounts);
  constants.reserve(count);
  clip.reserve(count);
  programs.reserve(count);
  raster::BatchScope batch(pass.device);
  for (const auto& list : wedges) {
    for (const PenumbraWedge& w : list) {
      constants.push_back(wedgeConstants<float>(w));
      constants.back().eye_inside = insideWedge(w, eye, 1e-9 * glm::length(bounds.hi - bounds.lo));
      std::vector<glm::vec4>& c = clip.emplace_back();
      c.reserve(w.triangles.size());
      for (const glm::dvec3& p : w.triangles)
        c.push_back(pass.geometry.toClip(glm::vec3(p)));
      shaders::PenumbraWedgeProgram<kInteger>& fs = programs.emplace_back();
      fs.wedge = &constants.back();
      fs.counts = &counts[(programs.size() - 1) * shaders::kWedgeCounts];
      fs.settings = &settings;
      fs.depth = &depth;
      eye_inside += constants.back().eye_inside;
      pass.device.draw(fb, constants.back().eye_inside ? inside : state,
                       std::span<const glm::vec4>(c), shaders::ClipPositionVertex{}, fs);
    }
  }
  pass.log.add(batch.submit());
  uint64_t totals[shaders::kWedgeCounts] = {};
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < shaders::kWedgeCounts; ++c)
      totals[c] += counts[i * shaders::kWedgeCounts + c].load();
  pass.log.count("wedges", count);
  pass.log.count("wedges_with_the_eye_inside", eye_inside);
  pass.log.count("eq3_evaluations", totals[shaders::kEvaluated]);
  pass.log.count("front_back_constants", totals[shaders::kPlaneConstant]);
  pass.log.count("shared_side_skips", totals[shaders::kSharedSkipped]);
  pass.log.count("non_finite", totals[shaders::kNonFinite]);
}

// The parameters, parsed once.
struct Wedge02Options {
  int k = 255;                  // LI units for full light
  std::string buffer = "r16";   // r16, r8, float32
  bool smooth = false;          // falloff 3s^2 - 2s^3
  bool skip_shared = true;      // s = 0 on a shared side plane
  bool single_division = true;  // eq3=single
  bool relative = false;        // umbra=hard: LI starts from the hard volume
  bool zmax_culling = true;
  bool exact = false;  // arithmetic=exact: the twin (wedge02_exact.hpp)
  WedgeOptions geometry;
  static Wedge02Options parse(const ParamValues& p) {
    Wedge02Options o;
    o.k = p.integer("k");
    o.buffer = p.choice("buffer");
    o.smooth = p.choice("falloff") == "smooth";
    o.skip_shared = p.boolean("skip_shared_sides");
    o.single_division = p.choice("eq3") == "single";
    o.relative = p.choice("umbra") == "hard";
    o.zmax_culling = p.boolean("zmax_culling");
    o.exact = p.choice("arithmetic") == "exact";
    o.geometry.parallel_degrees = p.number("parallel_degrees");
    o.geometry.independent_sides = p.choice("sides") == "independent";
    o.geometry.paper_sides = p.choice("sides") == "paper";
    o.geometry.connect_parallel = p.boolean("connect_parallel");
    o.geometry.acute_wedges = p.integer("acute_wedges");
    o.geometry.fill_refused = p.integer("fill_refused");
    o.geometry.acute_degrees = p.number("acute_degrees");
    return o;
  }
  bool integer() const { return buffer != "float32"; }
  raster::ColorFormat format() const {
    return buffer == "r16"  ? raster::ColorFormat::R16_SINT
           : buffer == "r8" ? raster::ColorFormat::R8_SINT
                            : raster::ColorFormat::R32F;
  }
};

// The prepass depth as an R32F texture the wedge program can read.
void copyDepth(VisibilityPass& pass, raster::ColorSurface& depth_copy) {
  PassScope scope(pass.log, "depth copy");
  pass.log.noteBuffer("depth copy", depth_copy);
  const raster::Texture source = raster::Texture::depth2D(*pass.framebuffer.depth_stencil);
  shaders::CopyTexel copy;
  copy.source = &source;
  raster::Framebuffer fb;
  fb.color[0] = &depth_copy;
  pass.log.add(pass.device.draw(fb, raster::PipelineState{},
                                std::span<const glm::vec4>(shaders::fullScreenQuad()),
                                shaders::ClipPositionVertex{}, copy));
}

// Every caster's wedges (section 4.1), the acute-vertex counts into the open pass.
std::vector<std::vector<PenumbraWedge>> castersWedges(VisibilityPass& pass, const glm::dvec3& c,
                                                      double r, const WedgeBounds& bounds,
                                                      const WedgeOptions& options) {
  std::vector<std::vector<PenumbraWedge>> wedges;
  uint64_t acute = 0, extra = 0, refused = 0, filled = 0;
  for (size_t i = 0; i < pass.scene.objects.size(); ++i) {
    if (!pass.scene.objects[i].casts) continue;
    WedgeStats st;
    wedges.push_back(buildPenumbraWedges(pass.scene.objects[i].mesh,
                                         pass.geometry.objects[i].adjacency, c, r, bounds, options,
                                         &st));
    acute += st.acute_vertices;
    extra += st.extra_wedges;
    refused += st.refused_joints;
    filled += st.filled_joints;
  }
  pass.log.count("acute_vertices", acute);
  pass.log.count("extra_wedges", extra);
  pass.log.count("refused_joints", refused);
  pass.log.count("filled_joints", filled);
  return wedges;
}

shaders::WedgeProgramSettings programSettings(const VisibilityPass& pass, const Wedge02Options& o) {
  shaders::WedgeProgramSettings settings;
  const Mat4 inv = inverse(pass.geometry.view_projection);
  for (int i = 0; i < 16; ++i)
    settings.inverse_vp[i] = static_cast<float>(inv[i]);
  settings.eye = glm::vec3(pass.scene.camera.eye);
  settings.width = pass.visibility.width();
  settings.height = pass.visibility.height();
  settings.k = static_cast<float>(o.k);
  settings.smooth = o.smooth;
  settings.skip_shared = o.skip_shared;
  settings.single_division = o.single_division;
  settings.relative = o.relative;
  return settings;
}

// umbra=hard: the hard volume from c into the stencil, then LI = k where
// the count is 0.
void hardUmbra(VisibilityPass& pass, const glm::dvec3& c, const Wedge02Options& o,
               raster::ColorSurface& li) {
  countShadowVolumes(pass, c, 0.0, chooseVolumeCounting(pass, "auto", c));
  if (o.integer()) {
    drawWhereStencil(pass, li, raster::CompareFunc::Equal, shaders::ConstantInteger{o.k});
  } else {
    drawWhereStencil(pass, li, raster::CompareFunc::Equal,
                     shaders::ConstantColor{glm::vec4(static_cast<float>(o.k))});
  }
}

}  // namespace

void PenumbraWedges2002::computeVisibility(VisibilityPass& pass) const {
  const Light& light = pass.scene.lights[pass.light];
  const glm::dvec3 c = light.center;
  const double r = sphereRadius(light);
  if (r == 0.0) {  // hard shadows, as the paper notes for radius 0
    pointLightFallback(pass, "shadow volumes (radius 0)");
    return;
  }
  const Wedge02Options o = Wedge02Options::parse(pass.params);
  if (o.buffer == "r8" && o.k > 127)
    throw InputError("wedge02: buffer=r8 holds [-128, 127], so k must be at most 127 (got " +
                     std::to_string(o.k) + ")");
  if (o.exact) {
    wedge02ExactTwin(pass, c, r,
                     {o.geometry, o.smooth, o.skip_shared, o.relative, o.single_division});
    return;
  }
  const int w = pass.visibility.width(), h = pass.visibility.height();

  raster::ColorSurface depth_copy(w, h, raster::ColorFormat::R32F);
  copyDepth(pass, depth_copy);

  std::optional<PassScope> wedge_pass;
  wedge_pass.emplace(pass.log, "penumbra wedges");
  const WedgeBounds bounds = wedgeBounds(pass.scene, c);
  const std::vector<std::vector<PenumbraWedge>> wedges =
      castersWedges(pass, c, r, bounds, o.geometry);
  const shaders::WedgeProgramSettings settings = programSettings(pass, o);
  raster::ColorSurface li(w, h, o.format());
  if (o.integer())
    li.clearInteger(o.relative ? 0 : o.k);
  else
    li.clearColor(glm::vec4(o.relative ? 0.0f : static_cast<float>(o.k)));
  pass.log.noteBuffer("light intensity", li);
  if (o.relative) {
    wedge_pass->end();
    PassScope umbra(pass.log, "hard shadow volumes (the umbra)");
    hardUmbra(pass, c, o, li);
    umbra.end({{"LI", &li, nullptr}});
    wedge_pass.emplace(pass.log, "penumbra wedges (differences)");
  }
  const raster::Texture depth = raster::Texture::tex2D(depth_copy);
  if (o.integer())
    drawWedges<true>(pass, wedges, settings, depth, bounds, o.zmax_culling, li);
  else
    drawWedges<false>(pass, wedges, settings, depth, bounds, o.zmax_culling, li);
  wedge_pass->end({{"LI", &li, nullptr}});

  PassScope resolve_pass(pass.log, "resolve");
  const raster::Texture source = raster::Texture::tex2D(li);
  std::array<std::atomic<uint64_t>, shaders::kResolveCounts> clamped{};
  shaders::LightIntensityResolve resolve;
  resolve.source = &source;
  resolve.k = static_cast<float>(o.k);
  resolve.counts = clamped.data();
  drawReceivers(pass, pass.visibility, raster::PipelineState{}, resolve);
  pass.log.count("li_below_zero", clamped[shaders::kBelowZero].load());
  pass.log.count("li_above_k", clamped[shaders::kAboveK].load());
  pass.log.count("li_not_finite", clamped[shaders::kNotFinite].load());
  resolve_pass.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace pipeline
