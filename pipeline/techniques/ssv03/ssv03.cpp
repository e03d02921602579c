#include "pipeline/techniques/ssv03/ssv03.hpp"

#include <atomic>
#include <memory>

#include <glm/geometric.hpp>

#include "pipeline/geometry/light_emission.hpp"
#include "pipeline/geometry/wedge_bounds.hpp"
#include "pipeline/passes/receivers.hpp"
#include "pipeline/passes/shadow_volumes.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/techniques/ssv03/coverage_tables.hpp"
#include "pipeline/techniques/ssv03/ssv_wedges.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/copy.hpp"
#include "shaders_cpp/ssv03/soft_shadow_volume.hpp"

namespace pipeline {

const TechniqueInfo& SoftShadowVolumes2003::info() const {
  static const TechniqueInfo kInfo{
      "ssv03",
      "optimized soft shadow volumes into carry-packed 8-bit targets",
      "Assarsson, Dougherty, Mounier & Akenine-Moller, An Optimized Soft Shadow Volume Algorithm "
      "with Real-Time Performance, Graphics Hardware 2003",
      {{"program",
        ParamSpec::Type::Choice,
        "analytic",
        0,
        0,
        {"analytic", "lut"},
        "the edge's coverage in float32 (analytic) or through the paper's tables (atan2 cube map "
        "and sector table, sampled with the GPU's bilinear filtering; a textured rect light: the "
        "32^4 8-bit 4D coverage table)"},
       {"angle_filter",
        ParamSpec::Type::Choice,
        "bilinear",
        0,
        0,
        {"bilinear", "nearest"},
        "lut: filtering of the atan2 cube map; bilinear blends across atan2's jump at angle pi "
        "(the -X face's middle rows), nearest does not but rounds the angle to the texel"},
       {"target",
        ParamSpec::Type::Choice,
        "packed",
        0,
        0,
        {"packed", "float32"},
        "V-buffer targets: two RGBA8 with carry bits above the data bits (the paper's), or R32F"},
       {"channels",
        ParamSpec::Type::Int,
        4,
        1,
        4,
        {},
        "packed: channels the value is split over (R least significant)"},
       {"carry_bits",
        ParamSpec::Type::Int,
        5,
        1,
        7,
        {},
        "packed: bits reserved for carries in each 8-bit channel (the data bits are the rest: the "
        "paper's 5 + 3 over 4 channels is a 12-bit value; its older scheme is channels=1 "
        "carry_bits=2)"},
       {"culling",
        ParamSpec::Type::Bool,
        true,
        0,
        0,
        {},
        "the paper's two-pass stencil culling per wedge half (else front faces with depth LESS "
        "and the program tests the half's planes)"},
       {"wedges",
        ParamSpec::Type::Choice,
        "tight",
        0,
        0,
        {"tight", "sphere"},
        "rect lights: wedges from the light's pyramids, or from the sphere through its corners"},
       {"bounds",
        ParamSpec::Type::Choice,
        "receivers",
        0,
        0,
        {"receivers", "scene"},
        "the box the wedge halves are cut from: the receivers' (all the program reads) or the "
        "whole scene's with the eye and the light (as wedge02)"},
       {"positions",
        ParamSpec::Type::Choice,
        "half",
        0,
        0,
        {"half", "float"},
        "the receivers' world positions as RGBA16F (the paper's) or RGBA32F"},
       {"overlap",
        ParamSpec::Type::Choice,
        "sum",
        0,
        0,
        {"sum", "approximate"},
        "sum: every loop's cover adds up (the basic algorithm); approximate: each silhouette loop "
        "drawn alone and merged as max(a, b) + min(a, b) / 2 (the paper's section 5.1; loop "
        "volumes counted z-pass)"},
       {"split",
        ParamSpec::Type::Int,
        1,
        1,
        4,
        {},
        "rect lights: split into n x n smaller lights, V averaged (the paper's section 5.2; "
        "textured: weighted by each part's emission, dark parts skipped)"}}};
  return kInfo;
}

namespace {

shaders::SsvLight programLight(const SoftShadowLight& l) {
  shaders::SsvLight p;
  p.rect = l.rect;
  p.center = glm::vec3(l.center);
  p.radius = static_cast<float>(l.radius);
  if (l.rect) {
    p.half_u = static_cast<float>(glm::length(l.half_u));
    p.half_v = static_cast<float>(glm::length(l.half_v));
    p.u = glm::vec3(glm::normalize(l.half_u));
    p.v = glm::vec3(glm::normalize(l.half_v));
  }
  return p;
}

// What one light's passes share: its target pair, the split table, the
// program's settings and the pipeline states of the hard and wedge draws.
// Textures point at surfaces held here, so it stays where it is built.
class LightPasses {
 public:
  LightPasses(const LightPasses&) = delete;  // its textures point into itself
  LightPasses& operator=(const LightPasses&) = delete;
  // `emission`: a textured light's grid over this (part of the) light, or null.
  LightPasses(VisibilityPass& pass, const SoftShadowLight& light, const raster::Texture& positions,
              const shaders::EmissionGrid<double>* emission)
      : pass_(pass),
        packed_(pass.params.choice("target") == "packed"),
        inner_(pass.visibility.width(), pass.visibility.height(), format()),
        outer_(pass.visibility.width(), pass.visibility.height(), format()),
        split_(splitTable(packed_ ? pass.params.integer("channels") : 1,
                          packed_ ? 8 - pass.params.integer("carry_bits") : 1)),
        split_texture_(raster::Texture::tex1D(split_)),
        sector_texture_(
            raster::Texture::tex2D(light.rect ? squareSectorTable() : sphereSectorTable())),
        inner_texture_(raster::Texture::tex2D(inner_)),
        outer_texture_(raster::Texture::tex2D(outer_)) {
    decode_.packed = packed_;
    decode_.channels = pass.params.integer("channels");
    decode_.data_bits = 8 - pass.params.integer("carry_bits");
    settings_.light = programLight(light);
    settings_.lut = pass.params.choice("program") == "lut";
    settings_.packed = packed_;
    settings_.positions = &positions;
    settings_.split = &split_texture_;
    settings_.tables.angle_cube = &angleCubeMap().texture;
    settings_.tables.sector = &sector_texture_;
    if (pass.params.choice("angle_filter") == "nearest")
      settings_.tables.angle_sampler.filter = raster::Filter::Nearest;
    if (emission != nullptr) {
      emission_ = toFloat(*emission);
      settings_.emission = &emission_;
      if (settings_.lut) {
        coverage4d_ = std::make_unique<raster::ColorSurface>(coverageTable4D(*emission));
        coverage4d_texture_ = raster::Texture::rectangle(*coverage4d_);
        pass.log.noteBuffer("4D coverage table", *coverage4d_);
        settings_.coverage4d = &coverage4d_texture_;
      }
    }
    culling_ = pass.params.boolean("culling");
    options_.tight_rect = pass.params.choice("wedges") == "tight";
    bounds_ = pass.params.choice("bounds") == "receivers" ? receiverBounds(pass.scene)
                                                          : wedgeBounds(pass.scene, light.center);
    clearTargets();
  }

  raster::ColorSurface& inner() { return inner_; }
  raster::ColorSurface& outer() { return outer_; }
  const SoftShadowWedgeOptions& wedgeOptions() const { return options_; }
  const WedgeBounds& bounds() const { return bounds_; }
  void clearTargets() {
    inner_.clearColor(glm::vec4(0.0f));
    outer_.clearColor(glm::vec4(0.0f));
  }

  // The hard volumes' faces counted into the targets (see below).
  void drawHardCounts(const ShadowVolumeStorage& storage, VolumeCounting counting);
  // Both halves of every wedge, culled or not, the program adding the terms.
  void drawWedgeHalves(const std::vector<SoftShadowWedge>& wedges, SoftShadowWedgeStats& stats);
  // V = 1 + (inner - outer) / max on the receivers.
  void resolve(raster::ColorSurface& out);
  // total_out = max(total_in, c) + min(total_in, c) / 2, c this loop's cover.
  void mergeLoop(const raster::Texture& total_in, raster::ColorSurface& total_out);
  // The counters of every wedge half drawn so far, into the open pass.
  void countInto(PassLog& log) const;

 private:
  raster::ColorFormat format() const {
    return packed_ ? raster::ColorFormat::RGBA8_UNORM : raster::ColorFormat::R32F;
  }

  VisibilityPass& pass_;
  bool packed_;
  raster::ColorSurface inner_, outer_, split_;
  raster::Texture split_texture_, sector_texture_, inner_texture_, outer_texture_;
  shaders::SsvDecode decode_;
  shaders::SsvSettings settings_;
  shaders::EmissionGrid<float> emission_;
  std::unique_ptr<raster::ColorSurface> coverage4d_;
  raster::Texture coverage4d_texture_;
  SoftShadowWedgeOptions options_;
  WedgeBounds bounds_;
  bool culling_ = true;
  uint64_t wedges_ = 0, shaded_ = 0, inside_ = 0, nonzero_ = 0, non_finite_ = 0, eye_inside_ = 0;
  SoftShadowWedgeStats stats_;
};

// The hard shadow from c as the paper's V-buffer counts it: every volume
// face that counts (z-pass: in front of the receiver; z-fail: behind it)
// adds the whole light (max) to the outer target where it enters the volume
// and to the inner target where it leaves, so V starts at 1 - (the signed
// count) and the overlap of several loops adds up.
void LightPasses::drawHardCounts(const ShadowVolumeStorage& storage, VolumeCounting counting) {
  const glm::vec4 full = packed_ ? split_texture_.fetch(1023, 0) : glm::vec4(1, 0, 0, 0);
  raster::PipelineState faces;
  faces.rasterizer.depth_clamp = true;
  faces.depth_stencil.depth_test = true;
  faces.depth_stencil.depth_write = false;
  // z-fail's faces count where LESS fails: GREATER_EQUAL passes exactly there.
  faces.depth_stencil.depth_func = counting == VolumeCounting::ZPass
                                       ? raster::CompareFunc::Less
                                       : raster::CompareFunc::GreaterEqual;
  faces.blend[0] = raster::BlendState::additive();
  pass_.device.beginBatch();
  for (int side = 0; side < 2; ++side) {
    // z-pass: front faces enter (outer), back faces leave (inner); z-fail
    // counts the back faces behind the receiver as entering.
    const bool front = (side == 0) == (counting == VolumeCounting::ZPass);
    faces.rasterizer.cull = front ? raster::CullMode::Back : raster::CullMode::Front;
    raster::Framebuffer fb = pass_.framebuffer;
    fb.color[0] = side == 0 ? &outer_ : &inner_;
    for (size_t i = 0; i < storage.clip.size(); ++i) {
      if (storage.clip[i].empty()) continue;
      pass_.device.draw(fb, faces, std::span<const glm::vec4>(storage.clip[i]),
                        std::span<const uint32_t>(storage.indices[i]),
                        shaders::ClipPositionVertex{}, shaders::ConstantColor{full});
    }
  }
  pass_.log.add(pass_.device.submitBatch());
}

void LightPasses::drawWedgeHalves(const std::vector<SoftShadowWedge>& wedges,
                                  SoftShadowWedgeStats& stats) {
  stats_.through_light += stats.through_light;
  stats_.open_ends += stats.open_ends;
  stats_.dropped_radial += stats.dropped_radial;
  raster::PipelineState mark;  // front faces in front of the receiver: stencil 1
  mark.rasterizer.cull = raster::CullMode::Back;
  mark.rasterizer.depth_clamp = true;
  mark.depth_stencil.depth_test = true;
  mark.depth_stencil.depth_write = false;
  mark.depth_stencil.depth_func = raster::CompareFunc::Less;
  mark.depth_stencil.stencil_test = true;
  mark.depth_stencil.front.pass = raster::StencilOp::Replace;
  mark.depth_stencil.front.ref = 1;
  mark.depth_stencil.back = mark.depth_stencil.front;
  mark.color_write_mask[0] = 0;
  raster::PipelineState shade;  // back faces behind the receiver where stencil is 1
  shade.rasterizer.cull = raster::CullMode::Front;
  shade.rasterizer.depth_clamp = true;
  shade.depth_stencil.depth_test = true;
  shade.depth_stencil.depth_write = false;
  shade.depth_stencil.depth_func = raster::CompareFunc::Greater;
  shade.depth_stencil.stencil_test = true;
  shade.depth_stencil.front.func = raster::CompareFunc::Equal;
  shade.depth_stencil.front.ref = 1;
  shade.depth_stencil.front.pass = raster::StencilOp::Zero;
  shade.depth_stencil.front.depth_fail = raster::StencilOp::Zero;
  shade.depth_stencil.back = shade.depth_stencil.front;
  shade.blend[0] = raster::BlendState::additive();
  raster::PipelineState shade_eye_inside = shade;  // no front faces to mark
  shade_eye_inside.depth_stencil.stencil_test = false;
  raster::PipelineState unculled;  // front faces in front of the receiver, planes in the program
  unculled.rasterizer.cull = raster::CullMode::Back;
  unculled.rasterizer.depth_clamp = true;
  unculled.depth_stencil.depth_test = true;
  unculled.depth_stencil.depth_write = false;
  unculled.depth_stencil.depth_func = raster::CompareFunc::Less;
  unculled.blend[0] = raster::BlendState::additive();

  pass_.framebuffer.depth_stencil->clearStencil(0);  // the culling's marks start at 0
  const size_t halves = wedges.size() * 2;
  std::vector<shaders::SsvHalfConstants> constants(halves);
  std::vector<std::vector<glm::vec4>> clip(halves);
  std::vector<shaders::SsvEdgeProgram> programs(halves);
  const auto counts = std::make_unique<std::atomic<uint64_t>[]>(halves * shaders::kSsvCounts);
  pass_.device.beginBatch();
  for (size_t i = 0; i < wedges.size(); ++i) {
    for (int half = 0; half < 2; ++half) {
      const size_t k = 2 * i + half;
      const SoftShadowWedge& wedge = wedges[i];
      shaders::SsvHalfConstants& c = constants[k];
      c.e0 = glm::vec3(wedge.e0);
      c.e1 = glm::vec3(wedge.e1);
      const std::vector<WedgePlane> planes = wedge.halfPlanes(half);
      c.plane_count = static_cast<int>(std::min<size_t>(planes.size(), shaders::kMaxHalfPlanes));
      for (int p = 0; p < c.plane_count; ++p)
        c.planes[p] = glm::vec4(glm::vec3(planes[p].n), static_cast<float>(planes[p].d));
      c.test_inside = !culling_ || wedge.eye_inside[half];
      eye_inside_ += wedge.eye_inside[half];
      for (const glm::dvec3& q : wedge.halves[half])
        clip[k].push_back(pass_.geometry.toClip(glm::vec3(q)));
      shaders::SsvEdgeProgram& fs = programs[k];
      fs.settings = &settings_;
      fs.half = &c;
      fs.counts = &counts[k * shaders::kSsvCounts];
      raster::Framebuffer target = pass_.framebuffer;
      target.color[0] = half == 0 ? &inner_ : &outer_;
      const std::span<const glm::vec4> tris(clip[k]);
      if (!culling_) {
        pass_.device.draw(target, unculled, tris, shaders::ClipPositionVertex{}, fs);
      } else if (wedge.eye_inside[half]) {
        pass_.device.draw(target, shade_eye_inside, tris, shaders::ClipPositionVertex{}, fs);
      } else {
        pass_.device.draw(pass_.framebuffer, mark, tris, shaders::ClipPositionVertex{},
                          raster::NullFragment{});
        pass_.device.draw(target, shade, tris, shaders::ClipPositionVertex{}, fs);
      }
    }
  }
  pass_.log.add(pass_.device.submitBatch());
  for (size_t k = 0; k < halves; ++k) {
    shaded_ += counts[k * shaders::kSsvCounts + shaders::kSsvShaded].load();
    inside_ += counts[k * shaders::kSsvCounts + shaders::kSsvInside].load();
    nonzero_ += counts[k * shaders::kSsvCounts + shaders::kSsvNonZero].load();
    non_finite_ += counts[k * shaders::kSsvCounts + shaders::kSsvNonFinite].load();
  }
  wedges_ += wedges.size();
}

void LightPasses::countInto(PassLog& log) const {
  log.count("wedges", wedges_);
  log.count("halves_with_the_eye_inside", eye_inside_);
  log.count("half_fragments_shaded", shaded_);
  log.count("half_fragments_inside", inside_);
  log.count("half_fragments_nonzero", nonzero_);
  log.count("non_finite_terms", non_finite_);
  log.count("edges_through_light", stats_.through_light);
  log.count("open_wedge_ends", stats_.open_ends);
  log.count("radial_edges_dropped", stats_.dropped_radial);
}

void LightPasses::resolve(raster::ColorSurface& out) {
  shaders::SsvResolve fs;
  fs.inner = &inner_texture_;
  fs.outer = &outer_texture_;
  fs.decode = decode_;
  drawReceivers(pass_, out, raster::PipelineState{}, fs);
}

void LightPasses::mergeLoop(const raster::Texture& total_in, raster::ColorSurface& total_out) {
  shaders::SsvMergeLoop fs;
  fs.inner = &inner_texture_;
  fs.outer = &outer_texture_;
  fs.total = &total_in;
  fs.decode = decode_;
  drawReceivers(pass_, total_out, raster::PipelineState{}, fs);
}

std::vector<SoftShadowWedge> castersWedges(VisibilityPass& pass, const SoftShadowLight& light,
                                           const SoftShadowWedgeOptions& options,
                                           const WedgeBounds& bounds, SoftShadowWedgeStats& stats) {
  std::vector<SoftShadowWedge> wedges;
  for (size_t i = 0; i < pass.scene.objects.size(); ++i) {
    if (!pass.scene.objects[i].casts) continue;
    SoftShadowWedgeStats st;
    std::vector<SoftShadowWedge> more =
        buildSoftShadowWedges(pass.scene.objects[i].mesh, pass.geometry.objects[i].adjacency, light,
                              bounds, pass.scene.camera.eye, options, &st);
    wedges.insert(wedges.end(), std::make_move_iterator(more.begin()),
                  std::make_move_iterator(more.end()));
    stats.through_light += st.through_light;
    stats.open_ends += st.open_ends;
    stats.dropped_radial += st.dropped_radial;
  }
  return wedges;
}

// One loop's volume sides at infinity, as silhouettes.hpp's shadowVolume builds
// them ((e1, e0, e0', e1'), out of the volume), for z-pass counting.
void loopVolume(VisibilityPass& pass, const TriangleMesh& mesh,
                const std::vector<SilhouetteEdge>& loop, const glm::dvec3& c,
                ShadowVolumeStorage& storage) {
  storage.clip.assign(1, {});
  storage.indices.assign(1, {});
  auto& clip = storage.clip[0];
  auto& idx = storage.indices[0];
  for (const SilhouetteEdge& e : loop) {
    const glm::dvec3 a(mesh.positions[e.from]), b(mesh.positions[e.to]);
    for (int copy = 0; copy < e.multiplicity; ++copy) {
      const auto base = static_cast<uint32_t>(clip.size());
      for (const glm::dvec4& p :
           {glm::dvec4(b, 1.0), glm::dvec4(a, 1.0), glm::dvec4(a - c, 0.0), glm::dvec4(b - c, 0.0)})
        clip.push_back(transformToClip(pass.geometry.view_projection, p));
      idx.insert(idx.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  }
}

// One light's V into `out` (R32F).
void softShadowsOfLight(VisibilityPass& pass, const SoftShadowLight& light,
                        const raster::Texture& positions,
                        const shaders::EmissionGrid<double>* emission, raster::ColorSurface& out) {
  LightPasses lp(pass, light, positions, emission);
  if (pass.params.choice("overlap") == "sum") {
    pass.log.begin("hard shadow volumes (the umbra)");
    {
      const VolumeCounting counting = chooseVolumeCounting(pass, "auto", light.center);
      ShadowVolumeStorage storage;
      prepareShadowVolumes(pass, light.center, 0.0, counting, storage);
      lp.drawHardCounts(storage, counting);
    }
    pass.log.end({{"inner", &lp.inner(), nullptr}, {"outer", &lp.outer(), nullptr}});
    pass.log.begin("wedge halves");
    SoftShadowWedgeStats stats;
    lp.drawWedgeHalves(castersWedges(pass, light, lp.wedgeOptions(), lp.bounds(), stats), stats);
    lp.countInto(pass.log);
    pass.log.end({{"inner", &lp.inner(), nullptr}, {"outer", &lp.outer(), nullptr}});
    pass.log.begin("resolve");
    lp.resolve(out);
    pass.log.end({{"V", &out, nullptr}});
    return;
  }
  // The overlap approximation: each silhouette loop's hard volume (z-pass)
  // and wedges alone, its cover merged into the total, the targets cleared.
  pass.log.begin("silhouette loops (overlap approximation)");
  const int w = out.width(), h = out.height();
  raster::ColorSurface totals[2] = {raster::ColorSurface(w, h, raster::ColorFormat::R32F),
                                    raster::ColorSurface(w, h, raster::ColorFormat::R32F)};
  totals[0].clearColor(glm::vec4(0.0f));
  const raster::Texture total_textures[2] = {raster::Texture::tex2D(totals[0]),
                                             raster::Texture::tex2D(totals[1])};
  const WedgeBounds& bounds = lp.bounds();
  int current = 0;
  uint64_t loops = 0;
  for (size_t i = 0; i < pass.scene.objects.size(); ++i) {
    if (!pass.scene.objects[i].casts) continue;
    const TriangleMesh& mesh = pass.scene.objects[i].mesh;
    const std::vector<SilhouetteEdge> sil =
        silhouetteEdges(pass.geometry.objects[i].adjacency, trianglesFacing(mesh, light.center));
    for (const std::vector<SilhouetteEdge>& loop : silhouetteLoops(sil)) {
      ShadowVolumeStorage storage;
      loopVolume(pass, mesh, loop, light.center, storage);
      lp.drawHardCounts(storage, VolumeCounting::ZPass);
      SoftShadowWedgeStats stats;
      lp.drawWedgeHalves(buildSoftShadowWedges(mesh, loop, light, bounds, pass.scene.camera.eye,
                                               lp.wedgeOptions(), &stats),
                         stats);
      lp.mergeLoop(total_textures[current], totals[1 - current]);
      current = 1 - current;
      lp.clearTargets();
      ++loops;
    }
  }
  lp.countInto(pass.log);
  pass.log.count("silhouette_loops", loops);
  pass.log.end({{"total", &totals[current], nullptr}});
  pass.log.begin("resolve");
  shaders::SsvOneMinusTotal fs;
  fs.total = &total_textures[current];
  drawReceivers(pass, out, raster::PipelineState{}, fs);
  pass.log.end({{"V", &out, nullptr}});
}

}  // namespace

void SoftShadowVolumes2003::computeVisibility(VisibilityPass& pass) const {
  const Light& scene_light = pass.scene.lights[pass.light];
  if (scene_light.isPoint()) {  // hard shadows, as for the wedges
    pass.log.begin("shadow volumes (point light)");
    ShadowVolumeStorage storage;
    pass.device.beginBatch();
    recordShadowVolumes(pass, scene_light.center, 0.0,
                        chooseVolumeCounting(pass, "auto", scene_light.center), storage);
    pass.log.add(pass.device.submitBatch());
    pass.log.end();
    markStencilShadowed(pass);
    return;
  }
  const int n = pass.params.integer("split");
  const bool rect = scene_light.type == LightType::Rect;
  if (n > 1 && !rect)
    throw InputError("ssv03: split needs a rect light (light " + std::to_string(pass.light) +
                     " is a sphere)");
  const int bits = pass.params.integer("channels") * (8 - pass.params.integer("carry_bits"));
  if (pass.params.choice("target") == "packed" && bits > 24)
    throw InputError(
        "ssv03: channels x (8 - carry_bits) must be at most 24 bits (float32's "
        "exact integers), got " +
        std::to_string(bits));
  const int w = pass.visibility.width(), h = pass.visibility.height();

  pass.log.begin("receiver positions");
  const bool half = pass.params.choice("positions") == "half";
  raster::ColorSurface positions(
      w, h, half ? raster::ColorFormat::RGBA16F : raster::ColorFormat::RGBA32F);
  positions.clearColor(glm::vec4(0.0f));
  drawReceivers(pass, positions, raster::PipelineState{}, shaders::WorldPosition{});
  pass.log.end({{"positions", &positions, nullptr}});
  const raster::Texture position_texture = raster::Texture::tex2D(positions);

  auto lightAt = [&](int i, int j) {
    SoftShadowLight l;
    l.rect = rect;
    l.radius = scene_light.radius;
    l.half_u = scene_light.half_u / static_cast<double>(n);
    l.half_v = scene_light.half_v / static_cast<double>(n);
    l.center = scene_light.center + (2.0 * i + 1.0 - n) / n * scene_light.half_u +
               (2.0 * j + 1.0 - n) / n * scene_light.half_v;
    return l;
  };
  const bool textured = hasEmission(scene_light);
  const shaders::EmissionGrid<double> grid =
      textured ? emissionGrid(scene_light) : shaders::EmissionGrid<double>{};
  if (n == 1) {
    softShadowsOfLight(pass, lightAt(0, 0), position_texture, textured ? &grid : nullptr,
                       pass.visibility);
  } else {
    raster::ColorSurface sum(w, h, raster::ColorFormat::R32F);
    sum.clearColor(glm::vec4(0.0f));
    raster::ColorSurface part(w, h, raster::ColorFormat::R32F);
    uint64_t dark = 0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        // Each part weighted by its share of the emission (1 / n^2 untextured);
        // a part of a textured light that emits nothing is skipped.
        double share = 1.0 / (n * n);
        shaders::EmissionGrid<double> part_grid;
        if (textured) {
          part_grid = emissionSubGrid(grid, (2.0 * i - n) / n, (2.0 * i + 2 - n) / n,
                                      (2.0 * j - n) / n, (2.0 * j + 2 - n) / n, share);
          if (share == 0.0) {
            ++dark;
            continue;
          }
        }
        part.clearColor(glm::vec4(0.0f));
        softShadowsOfLight(pass, lightAt(i, j), position_texture, textured ? &part_grid : nullptr,
                           part);
        pass.log.begin("sum of the split lights");
        const raster::Texture source = raster::Texture::tex2D(part);
        shaders::CopyTexel add;
        add.source = &source;
        add.scale = static_cast<float>(share);
        raster::PipelineState blend;
        blend.blend[0] = raster::BlendState::additive();
        drawReceivers(pass, sum, blend, add);
        pass.log.end();
      }
    }
    pass.log.begin("visibility");
    pass.log.count("dark_split_lights_skipped", dark);
    const raster::Texture source = raster::Texture::tex2D(sum);
    shaders::CopyTexel copy;
    copy.source = &source;
    drawReceivers(pass, pass.visibility, raster::PipelineState{}, copy);
    pass.log.end({{"V", &pass.visibility, nullptr}});
  }
}

}  // namespace pipeline
