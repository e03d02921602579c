#include "pipeline/techniques/ssv03/ssv03.hpp"

#include <array>
#include <atomic>
#include <memory>

#include <glm/geometric.hpp>

#include "pipeline/geometry/light_emission.hpp"
#include "pipeline/geometry/wedge_bounds.hpp"
#include "pipeline/passes/culled_solids.hpp"
#include "pipeline/passes/pass_states.hpp"
#include "pipeline/passes/receivers.hpp"
#include "pipeline/passes/shadow_volumes.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/techniques/ssv03/coverage_tables.hpp"
#include "pipeline/techniques/ssv03/ssv03_exact.hpp"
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
      {param::choice("program", {"lut", "analytic"}, "lut",
                     "the edge's coverage through the paper's tables (atan2 cube map and sector "
                     "table; a textured rect light: the 32^4 8-bit 4D coverage table) or in "
                     "float32 from the exact polygon area and a polynomial atan2 (analytic)"),
       param::choice(
           "angle_filter", {"nearest", "bilinear"}, "nearest",
           "lut: filtering of the atan2 cube map; nearest rounds the angle to the texel (within "
           "1/128 rad), bilinear is finer but blends across atan2's jump at angle pi (the -X "
           "face's middle rows: streaks)"),
       param::choice("target", {"packed", "float32"}, "packed",
                     "V-buffer targets: two RGBA8 with carry bits above the data bits (the "
                     "paper's), or R32F"),
       param::integer("channels", 1, 4, 4,
                      "packed: channels the value is split over (R least significant)"),
       param::integer("carry_bits", 1, 7, 5,
                      "packed: bits reserved for carries in each 8-bit channel (the data bits are "
                      "the rest: the paper's 5 + 3 over 4 channels hold a 12-bit sum; its older "
                      "scheme is channels=1 carry_bits=2); each term still has the 1,024-entry "
                      "split table's 1/1023 steps"),
       param::flag("culling", true,
                   "the paper's two-pass stencil culling per wedge half (else front faces with "
                   "depth LESS and the program tests the half's planes)"),
       param::choice(
           "wedges", {"tight", "sphere"}, "tight",
           "rect lights: wedges from the light's pyramids, or from the sphere through its corners"),
       param::choice("bounds", {"receivers", "scene"}, "receivers",
                     "the box the wedge halves are cut from: the receivers' (all the program "
                     "reads) or the whole scene's with the eye and the light (as wedge02)"),
       param::choice("positions", {"half", "float"}, "half",
                     "the receivers' world positions as RGBA16F (the paper's) or RGBA32F"),
       param::choice("overlap", {"sum", "approximate"}, "sum",
                     "sum: every loop's cover adds up (the basic algorithm); approximate: each "
                     "silhouette loop drawn alone and merged as max(a, b) + min(a, b) / 2 (the "
                     "paper's section 5.1; loop volumes counted z-pass)"),
       param::choice("overlap_total", {"ba16", "float32"}, "ba16",
                     "approximate, target=packed: ba16 is the paper's layout, the loop in r/g of "
                     "both targets and the total in the inner one's b/a as 16-bit fixed point; "
                     "float32: the loop in all the channels, the total in an R32F ping-pong "
                     "(target=float32 always keeps the float total)"),
       param::integer("loop_carry_bits", 1, 7, 3,
                      "overlap_total=ba16: carry bits of each of the loop's two channels (3: 2 x 5 "
                      "data bits, a 10-bit sum as fine as the split table's 1/1023 steps, with 8 "
                      "levels of overlap per channel)"),
       param::integer(
           "split", 1, 4, 1,
           "rect lights: split into n x n smaller lights, V averaged (the paper's section 5.2; "
           "textured: weighted by each part's emission, dark parts skipped)"),
       param::arithmetic("the same algorithm per pixel on the CPU in double (no tables, packing "
                         "or buffer rounding)")}};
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

// Part (i, j) of the light split into n x n (n = 1: the light itself).
SoftShadowLight splitPart(const Light& light, int n, int i, int j) {
  SoftShadowLight l;
  l.rect = light.type == LightType::Rect;
  l.radius = light.radius;
  l.half_u = light.half_u / static_cast<double>(n);
  l.half_v = light.half_v / static_cast<double>(n);
  l.center = light.center + (2.0 * i + 1.0 - n) / n * light.half_u +
             (2.0 * j + 1.0 - n) / n * light.half_v;
  return l;
}

// The parameters, parsed once.
struct Ssv03Options {
  bool lut = false;             // program=lut: the paper's tables
  bool nearest_angles = false;  // angle_filter=nearest
  bool packed = true;           // target=packed (else R32F)
  int channels = 4, carry_bits = 5;
  bool culling = true;
  bool tight_rect = true;       // wedges=tight
  bool receiver_bounds = true;  // bounds=receivers
  bool half_positions = true;   // positions=half (RGBA16F)
  bool approximate_overlap = false;
  bool ba_total = false;  // overlap_total=ba16 with the packed targets
  int loop_carry_bits = 3;
  int split = 1;
  bool exact = false;  // arithmetic=exact: the twin (ssv03_exact.hpp)
  static Ssv03Options parse(const ParamValues& p) {
    Ssv03Options o;
    o.lut = p.choice("program") == "lut";
    o.nearest_angles = p.choice("angle_filter") == "nearest";
    o.packed = p.choice("target") == "packed";
    o.channels = p.integer("channels");
    o.carry_bits = p.integer("carry_bits");
    o.culling = p.boolean("culling");
    o.tight_rect = p.choice("wedges") == "tight";
    o.receiver_bounds = p.choice("bounds") == "receivers";
    o.half_positions = p.choice("positions") == "half";
    o.approximate_overlap = p.choice("overlap") == "approximate";
    o.ba_total = o.approximate_overlap && o.packed && p.choice("overlap_total") == "ba16";
    o.loop_carry_bits = p.integer("loop_carry_bits");
    o.split = p.integer("split");
    o.exact = p.choice("arithmetic") == "exact";
    return o;
  }
  // The packing of the values the wedges and volume faces blend: the loop's
  // r/g in the paper's overlap layout, else `channels` x (8 - carry_bits).
  shaders::CarryPacking packing() const {
    if (!packed) return {1, 1};
    if (ba_total) return {2, 8 - loop_carry_bits};
    return {channels, 8 - carry_bits};
  }
};

// The 32^4 table of the emission of the scene's frame, built again for
// every frame (and every split part): its own pass, so stats.json times it.
raster::ColorSurface frameCoverageTable(VisibilityPass& pass,
                                        const shaders::EmissionGrid<double>& emission) {
  PassScope scope(pass.log, "4D coverage table");
  raster::ColorSurface table = coverageTable4D(emission);
  pass.log.noteBuffer("4D coverage table", table);
  pass.log.count("frame", static_cast<uint64_t>(pass.scene.frame));
  scope.end({});
  return table;
}

// What one light's passes share: its target pair, the split table and the
// program's settings. Textures point at surfaces held here, so it stays
// where it is built.
class LightPasses {
 public:
  LightPasses(const LightPasses&) = delete;  // its textures point into itself
  LightPasses& operator=(const LightPasses&) = delete;
  // `emission`: a textured light's grid over this (part of the) light, or null.
  LightPasses(VisibilityPass& pass, const Ssv03Options& o, const SoftShadowLight& light,
              const raster::Texture& positions, const shaders::EmissionGrid<double>* emission)
      : pass_(pass),
        options_(o),
        inner_(pass.visibility.width(), pass.visibility.height(), format()),
        outer_(pass.visibility.width(), pass.visibility.height(), format()),
        snapshot_(o.ba_total ? raster::ColorSurface(pass.visibility.width(),
                                                    pass.visibility.height(), format())
                             : raster::ColorSurface(1, 1, format())),
        split_(splitTable(o.packing())),
        split_texture_(raster::Texture::tex1D(split_)),
        sector_texture_(
            raster::Texture::tex2D(light.rect ? squareSectorTable() : sphereSectorTable())),
        inner_texture_(raster::Texture::tex2D(inner_)),
        outer_texture_(raster::Texture::tex2D(outer_)),
        snapshot_texture_(raster::Texture::tex2D(snapshot_)) {
    decode_.packed = o.packed;
    decode_.packing = o.packing();
    settings_.light = programLight(light);
    settings_.lut = o.lut;
    settings_.packed = o.packed;
    settings_.positions = &positions;
    settings_.split = &split_texture_;
    settings_.tables.angle_cube = &angleCubeMap().texture;
    settings_.tables.sector = &sector_texture_;
    if (o.nearest_angles) settings_.tables.angle_sampler.filter = raster::Filter::Nearest;
    if (emission != nullptr) {
      emission_ = toFloat(*emission);
      settings_.emission = &emission_;
      if (settings_.lut) {
        coverage4d_ = std::make_unique<raster::ColorSurface>(frameCoverageTable(pass, *emission));
        coverage4d_texture_ = raster::Texture::rectangle(*coverage4d_);
        settings_.coverage4d = &coverage4d_texture_;
      }
    }
    wedge_options_.tight_rect = o.tight_rect;
    bounds_ =
        o.receiver_bounds ? receiverBounds(pass.scene) : wedgeBounds(pass.scene, light.center);
    clearTargets();
  }

  raster::ColorSurface& inner() { return inner_; }
  raster::ColorSurface& outer() { return outer_; }
  const SoftShadowWedgeOptions& wedgeOptions() const { return wedge_options_; }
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
  // The same in the paper's layout: the total in the inner target's b/a,
  // the loop's r/g cleared by the pass, the outer target cleared.
  void mergeLoopIntoBA();
  const raster::Texture& innerTexture() const { return inner_texture_; }
  // The counters of every wedge half drawn so far, into the open pass.
  void countInto(PassLog& log) const;

 private:
  // The merge program over `inner` and the outer target into `out` (total_in
  // null: the total in inner's b/a), counting saturated loop pixels.
  void drawMerge(const raster::Texture& inner, const raster::Texture* total_in,
                 raster::ColorSurface& out);
  raster::ColorFormat format() const {
    return options_.packed ? raster::ColorFormat::RGBA8_UNORM : raster::ColorFormat::R32F;
  }
  // In the paper's overlap layout the blends write r/g only: b/a hold the total.
  raster::PipelineState loopWrites(raster::PipelineState state) const {
    if (options_.ba_total) state.color_write_mask[0] = 0x3;
    return state;
  }

  VisibilityPass& pass_;
  const Ssv03Options& options_;
  raster::ColorSurface inner_, outer_, snapshot_, split_;
  raster::Texture split_texture_, sector_texture_, inner_texture_, outer_texture_,
      snapshot_texture_;
  shaders::SsvDecode decode_;
  shaders::SsvSettings settings_;
  shaders::EmissionGrid<float> emission_;
  std::unique_ptr<raster::ColorSurface> coverage4d_;
  raster::Texture coverage4d_texture_;
  SoftShadowWedgeOptions wedge_options_;
  WedgeBounds bounds_;
  uint64_t wedges_ = 0, shaded_ = 0, inside_ = 0, nonzero_ = 0, non_finite_ = 0, eye_inside_ = 0;
  uint64_t loop_saturated_ = 0;
  SoftShadowWedgeStats stats_;
};

// The hard shadow from c as the paper's V-buffer counts it: every volume
// face that counts (z-pass: in front of the receiver; z-fail: behind it)
// adds the whole light (max) to the outer target where it enters the volume
// and to the inner target where it leaves, so V starts at 1 - (the signed
// count) and the overlap of several loops adds up.
void LightPasses::drawHardCounts(const ShadowVolumeStorage& storage, VolumeCounting counting) {
  const glm::vec4 full = options_.packed ? split_texture_.fetch(1023, 0) : glm::vec4(1, 0, 0, 0);
  // z-fail's faces count where LESS fails: GREATER_EQUAL passes exactly there.
  raster::PipelineState faces = loopWrites(
      additiveFacesPass(counting == VolumeCounting::ZPass ? raster::CompareFunc::Less
                                                          : raster::CompareFunc::GreaterEqual,
                        raster::CullMode::None));
  raster::BatchScope batch(pass_.device);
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
  pass_.log.add(batch.submit());
}

void LightPasses::drawWedgeHalves(const std::vector<SoftShadowWedge>& wedges,
                                  SoftShadowWedgeStats& stats) {
  stats_.through_light += stats.through_light;
  stats_.open_ends += stats.open_ends;
  stats_.dropped_radial += stats.dropped_radial;
  const CulledSolidStates states =
      culledSolidStates([&](raster::PipelineState s) { return loopWrites(s); });

  pass_.framebuffer.depth_stencil->clearStencil(0);  // the culling's marks start at 0
  const size_t halves = wedges.size() * 2;
  std::vector<shaders::SsvHalfConstants> constants(halves);
  std::vector<std::vector<glm::vec4>> clip(halves);
  std::vector<shaders::SsvEdgeProgram> programs(halves);
  const auto counts = std::make_unique<std::atomic<uint64_t>[]>(halves * shaders::kSsvCounts);
  raster::BatchScope batch(pass_.device);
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
      c.test_inside = !options_.culling || wedge.eye_inside[half];
      eye_inside_ += wedge.eye_inside[half];
      for (const glm::dvec3& q : wedge.halves[half])
        clip[k].push_back(pass_.geometry.toClip(glm::vec3(q)));
      shaders::SsvEdgeProgram& fs = programs[k];
      fs.settings = &settings_;
      fs.half = &c;
      fs.counts = &counts[k * shaders::kSsvCounts];
      raster::Framebuffer target = pass_.framebuffer;
      target.color[0] = half == 0 ? &inner_ : &outer_;
      drawCulledSolid(pass_.device, pass_.framebuffer, target, states, options_.culling,
                      wedge.eye_inside[half], std::span<const glm::vec4>(clip[k]), fs);
    }
  }
  pass_.log.add(batch.submit());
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
  if (options_.approximate_overlap) log.count("loop_pixels_saturated", loop_saturated_);
}

void LightPasses::resolve(raster::ColorSurface& out) {
  std::array<std::atomic<uint64_t>, shaders::kSsvResolveCounts> clamped{};
  shaders::SsvResolve fs;
  fs.inner = &inner_texture_;
  fs.outer = &outer_texture_;
  fs.decode = decode_;
  fs.counts = clamped.data();
  drawReceivers(pass_, out, raster::PipelineState{}, fs);
  pass_.log.count("v_below_zero", clamped[shaders::kSsvBelowZero].load());
  pass_.log.count("v_above_one", clamped[shaders::kSsvAboveOne].load());
  pass_.log.count("v_not_finite", clamped[shaders::kSsvNotFinite].load());
}

void LightPasses::drawMerge(const raster::Texture& inner, const raster::Texture* total_in,
                            raster::ColorSurface& out) {
  std::array<std::atomic<uint64_t>, shaders::kSsvMergeCounts> counts{};
  shaders::SsvMergeLoop fs;
  fs.inner = &inner;
  fs.outer = &outer_texture_;
  fs.total = total_in;
  fs.decode = decode_;
  fs.counts = counts.data();
  drawReceivers(pass_, out, raster::PipelineState{}, fs);
  loop_saturated_ += counts[shaders::kSsvLoopSaturated].load();
}

void LightPasses::mergeLoop(const raster::Texture& total_in, raster::ColorSurface& total_out) {
  drawMerge(inner_texture_, &total_in, total_out);
}

// A pass cannot sample the target it writes, so the inner target is first
// copied (as glCopyTexSubImage would) and the merge reads the copy.
void LightPasses::mergeLoopIntoBA() {
  snapshot_ = inner_;
  drawMerge(snapshot_texture_, nullptr, inner_);
  outer_.clearColor(glm::vec4(0.0f));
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

// The basic algorithm: the hard volumes' counts, every wedge half adding its
// term, V resolved from the target pair.
void summedOverlap(VisibilityPass& pass, const SoftShadowLight& light, LightPasses& lp,
                   raster::ColorSurface& out) {
  {
    PassScope umbra(pass.log, "hard shadow volumes (the umbra)");
    const VolumeCounting counting = chooseVolumeCounting(pass, "auto", light.center);
    ShadowVolumeStorage storage;
    prepareShadowVolumes(pass, light.center, 0.0, counting, storage);
    lp.drawHardCounts(storage, counting);
    umbra.end({{"inner", &lp.inner(), nullptr}, {"outer", &lp.outer(), nullptr}});
  }
  {
    PassScope halves(pass.log, "wedge halves");
    SoftShadowWedgeStats stats;
    lp.drawWedgeHalves(castersWedges(pass, light, lp.wedgeOptions(), lp.bounds(), stats), stats);
    lp.countInto(pass.log);
    halves.end({{"inner", &lp.inner(), nullptr}, {"outer", &lp.outer(), nullptr}});
  }
  PassScope resolve(pass.log, "resolve");
  lp.resolve(out);
  resolve.end({{"V", &out, nullptr}});
}

// The overlap approximation: each silhouette loop's hard volume (z-pass)
// and wedges alone, its cover merged into the total (the inner target's b/a
// in the paper's layout, else an R32F ping-pong), the loop's values cleared.
void approximateOverlap(VisibilityPass& pass, const Ssv03Options& o, const SoftShadowLight& light,
                        LightPasses& lp, raster::ColorSurface& out) {
  PassScope loops_pass(pass.log, "silhouette loops (overlap approximation)");
  // The R32F ping-pong of the float total (1 x 1 and unused with ba16).
  const int w = o.ba_total ? 1 : out.width(), h = o.ba_total ? 1 : out.height();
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
      if (o.ba_total) {
        lp.mergeLoopIntoBA();
      } else {
        lp.mergeLoop(total_textures[current], totals[1 - current]);
        current = 1 - current;
        lp.clearTargets();
      }
      ++loops;
    }
  }
  lp.countInto(pass.log);
  pass.log.count("silhouette_loops", loops);
  if (o.ba_total) {
    loops_pass.end({{"inner (total in b/a)", &lp.inner(), nullptr}});
  } else {
    loops_pass.end({{"total", &totals[current], nullptr}});
  }
  PassScope resolve(pass.log, "resolve");
  shaders::SsvOneMinusTotal fs;
  fs.total = o.ba_total ? &lp.innerTexture() : &total_textures[current];
  fs.in_ba = o.ba_total;
  drawReceivers(pass, out, raster::PipelineState{}, fs);
  resolve.end({{"V", &out, nullptr}});
}

// One light's V into `out` (R32F).
void softShadowsOfLight(VisibilityPass& pass, const Ssv03Options& o, const SoftShadowLight& light,
                        const raster::Texture& positions,
                        const shaders::EmissionGrid<double>* emission, raster::ColorSurface& out) {
  LightPasses lp(pass, o, light, positions, emission);
  if (o.approximate_overlap) {
    approximateOverlap(pass, o, light, lp, out);
  } else {
    summedOverlap(pass, light, lp, out);
  }
}

// The receivers' world positions, the one thing the edge program reads per pixel.
void receiverPositions(VisibilityPass& pass, raster::ColorSurface& positions) {
  PassScope scope(pass.log, "receiver positions");
  positions.clearColor(glm::vec4(0.0f));
  drawReceivers(pass, positions, raster::PipelineState{}, shaders::WorldPosition{});
  scope.end({{"positions", &positions, nullptr}});
}

// Light splitting (section 5.2): n x n parts, each one's V weighted by its
// share of the emission (1 / n^2 untextured; n = 1: the light itself with
// its whole grid); a part of a textured light that emits nothing is
// skipped, and counted in `dark`. `grids` holds the parts' sub-grids.
std::vector<SsvLightPart> lightParts(const Light& scene_light, int n,
                                     const shaders::EmissionGrid<double>* grid,
                                     std::vector<shaders::EmissionGrid<double>>& grids,
                                     uint64_t& dark) {
  std::vector<SsvLightPart> parts;
  if (n == 1) {
    parts.push_back({splitPart(scene_light, 1, 0, 0), grid, 1.0});
    return parts;
  }
  grids.reserve(static_cast<size_t>(n) * n);  // the parts point into it
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      double share = 1.0 / (n * n);
      const shaders::EmissionGrid<double>* part_grid = nullptr;
      if (grid != nullptr) {
        grids.push_back(emissionSubGrid(*grid, (2.0 * i - n) / n, (2.0 * i + 2 - n) / n,
                                        (2.0 * j - n) / n, (2.0 * j + 2 - n) / n, share));
        if (share == 0.0) {
          ++dark;
          continue;
        }
        part_grid = &grids.back();
      }
      parts.push_back({splitPart(scene_light, n, i, j), part_grid, share});
    }
  }
  return parts;
}

// The split light's parts, each one's V added with its weight.
void splitLight(VisibilityPass& pass, const Ssv03Options& o, const std::vector<SsvLightPart>& parts,
                uint64_t dark, const raster::Texture& positions) {
  const int w = pass.visibility.width(), h = pass.visibility.height();
  raster::ColorSurface sum(w, h, raster::ColorFormat::R32F);
  sum.clearColor(glm::vec4(0.0f));
  raster::ColorSurface part(w, h, raster::ColorFormat::R32F);
  for (const SsvLightPart& p : parts) {
    part.clearColor(glm::vec4(0.0f));
    softShadowsOfLight(pass, o, p.light, positions, p.emission, part);
    PassScope scope(pass.log, "sum of the split lights");
    const raster::Texture source = raster::Texture::tex2D(part);
    shaders::CopyTexel add;
    add.source = &source;
    add.scale = static_cast<float>(p.share);
    // Every pixel once, by a full-screen quad: over the receivers with depth
    // EQUAL a pixel where two receiver triangles tie in depth added its part
    // twice (V = 2, StressCases.Ssv03SumsEachSplitPartOncePerPixel). A pixel
    // without a receiver adds its part's clear, 0; the copy below reads only
    // the receivers'.
    raster::Framebuffer fb;
    fb.color[0] = &sum;
    pass.log.add(pass.device.draw(fb, additiveColorPass(),
                                  std::span<const glm::vec4>(shaders::fullScreenQuad()),
                                  shaders::ClipPositionVertex{}, add));
  }
  PassScope scope(pass.log, "visibility");
  pass.log.count("dark_split_lights_skipped", dark);
  const raster::Texture source = raster::Texture::tex2D(sum);
  shaders::CopyTexel copy;
  copy.source = &source;
  drawReceivers(pass, pass.visibility, raster::PipelineState{}, copy);
  scope.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace

void SoftShadowVolumes2003::computeVisibility(VisibilityPass& pass) const {
  const Light& scene_light = pass.scene.lights[pass.light];
  if (scene_light.isPoint()) {  // hard shadows, as for the wedges
    pointLightFallback(pass, "shadow volumes (point light)");
    return;
  }
  const Ssv03Options o = Ssv03Options::parse(pass.params);
  if (o.split > 1 && scene_light.type != LightType::Rect)
    throw InputError("ssv03: split needs a rect light (light " + std::to_string(pass.light) +
                     (scene_light.type == LightType::Disk ? " is a disk)" : " is a sphere)"));
  const int bits = o.packing().channels * o.packing().data_bits;
  if (o.packed && bits > 24)
    throw InputError(
        "ssv03: channels x (8 - carry_bits) must be at most 24 bits (float32's "
        "exact integers), got " +
        std::to_string(bits));

  const bool textured = hasEmission(scene_light);
  const shaders::EmissionGrid<double> grid =
      textured ? emissionGrid(scene_light) : shaders::EmissionGrid<double>{};
  std::vector<shaders::EmissionGrid<double>> part_grids;
  uint64_t dark = 0;
  const std::vector<SsvLightPart> parts =
      lightParts(scene_light, o.split, textured ? &grid : nullptr, part_grids, dark);
  if (o.exact) {
    ssv03ExactTwin(pass, parts, {{o.tight_rect}, o.receiver_bounds, o.approximate_overlap});
    pass.log.count("dark_split_lights_skipped", dark);
    return;
  }

  raster::ColorSurface positions(
      pass.visibility.width(), pass.visibility.height(),
      o.half_positions ? raster::ColorFormat::RGBA16F : raster::ColorFormat::RGBA32F);
  receiverPositions(pass, positions);
  const raster::Texture position_texture = raster::Texture::tex2D(positions);
  if (o.split == 1) {
    const SsvLightPart& whole = parts.front();
    softShadowsOfLight(pass, o, whole.light, position_texture, whole.emission, pass.visibility);
  } else {
    splitLight(pass, o, parts, dark, position_texture);
  }
}

}  // namespace pipeline
