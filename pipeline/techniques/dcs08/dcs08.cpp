#include "pipeline/techniques/dcs08/dcs08.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <memory>

#include <glm/geometric.hpp>

#include "pipeline/geometry/light_emission.hpp"
#include "pipeline/geometry/sample_pattern.hpp"
#include "pipeline/geometry/wedge_bounds.hpp"
#include "pipeline/passes/culled_solids.hpp"
#include "pipeline/passes/pass_states.hpp"
#include "pipeline/passes/receivers.hpp"
#include "pipeline/passes/shadow_volumes.hpp"
#include "pipeline/scene/input_error.hpp"
#include "pipeline/techniques/dcs08/counter_layout.hpp"
#include "pipeline/techniques/dcs08/dcs08_exact.hpp"
#include "pipeline/techniques/dcs08/dcs_edges.hpp"
#include "pipeline/techniques/dcs08/dcs_tables.hpp"
#include "pipeline/techniques/dcs08/opacity_units.hpp"
#include "shaders_cpp/basic.hpp"
#include "shaders_cpp/dcs08/depth_complexity.hpp"
#include "shaders_cpp/dcs08/sample_lighting.hpp"

namespace pipeline {

const TechniqueInfo& DepthComplexitySampling2008::info() const {
  static const TechniqueInfo kInfo{
      "dcs08",
      "depth-complexity sampling: a counter per light sample, packed in float32 targets",
      "Forest, Barthe & Paulin, Accurate Shadows by Depth Complexity Sampling, Eurographics 2008",
      {param::integer("samples", 1, shaders::kDcsMaxSamples, 64,
                      "light samples N, stratified on a near-square grid (64: 8 x 8, 128: 8 x 16)"),
       param::choice("base", {"auto", "256", "64", "16", "8"}, "auto",
                     "counter base: 256, 64, 16 or 8 hold 3, 4, 6 or 8 counters of 8, 6, 4 or 3 "
                     "bits a float32 channel; auto picks the smallest whose counters hold the "
                     "frame's largest hard count + 1 (stats.json says which and why)"),
       param::integer("targets", 1, shaders::kDcsMaxTargets, 4,
                      "the most RGBA32F counter targets (MRT; the slides' 4)"),
       param::choice("coverage", {"discrete", "naive"}, "discrete",
                     "which samples an edge covers: the slides' tables (a sector cube map and a "
                     "line table of sample bit fields) or every sample tested in float"),
       param::integer("sector_lut", 8, 256, 64,
                      "discrete: texels a side of each sector cube-map face (the slides' 64)"),
       param::integer("line_lut", 16, 2048, 512,
                      "discrete: texels a side of the line table (the slides' 512)"),
       param::choice("positions", {"byte", "float"}, "byte",
                     "sample positions in the texture: 1 byte a coordinate, 8 samples a RGBA32F "
                     "texel (the slides'), or exact floats"),
       param::integer("decorrelation", 0, 64, 16,
                      "tile of per-pixel pattern transforms (a rotation on disks, one of the "
                      "square's 8 symmetries on rects); 0: every pixel the same pattern"),
       param::integer("seed", 0, 1 << 30, 1, "the sample pattern's and the tile's seed"),
       param::flag("interleave", false,
                   "4x4 interleaved sampling: the tile is 4 x 4 (decorrelation ignored) and a "
                   "filtering pass recombines its 16 patterns (the mean over the 4 x 4 window "
                   "of the receivers within 2 pixel footprints)"),
       param::number("lift", 0.0, 1.0 / 64.0, 1.0 / 1048576.0,
                     "receiver points lifted off their surface along the eye ray by this times "
                     "their largest coordinate (so a caster's own surface counts it for the "
                     "samples behind it, as a ray leaving the surface finds it)"),
       param::flag("culling", true,
                   "the two-pass stencil culling per wedge half (else front faces with depth "
                   "LESS, the program testing the half's planes)"),
       param::integer("opacity_levels", 1, 16, 4,
                      "semi-opaque casters: opacity in whole units of 1 / levels (rounded to "
                      "nearest), each caster counting its units in D, Sat(D) = min(D, levels) / "
                      "levels; ignored (1) when every caster is opaque; at most 16, so that the "
                      "8-bit stencil holds 15 opaque layers"),
       param::choice("lighting", {"modulate", "per_sample"}, "modulate",
                     "modulate: V scales the light centre's Blinn-Phong (the slides' v_coef); "
                     "per_sample: every light sample lights the point itself, seen 1 - Sat(D_i) "
                     "of the way (the slides' direct illumination from the visibility queries; "
                     "V is still written)"),
       param::choice("wedges", {"tight", "sphere"}, "tight",
                     "rect lights: wedges from the light's pyramids, or from its bounding sphere"),
       param::arithmetic("the same algorithm per pixel on the CPU in double (integer counters, "
                         "exact-float sample positions, no tables)")}};
  return kInfo;
}

namespace {

struct Dcs08Options {
  int samples = 64;
  int base = 0;  // 0 = auto
  int max_targets = 4;
  bool discrete = true;
  int sector_lut = 64, line_lut = 512;
  bool byte_positions = true;
  int decorrelation = 16;
  uint64_t seed = 1;
  bool interleave = false;
  double lift = 1.0 / 1048576.0;
  bool culling = true;
  int opacity_levels = 4;
  bool per_sample = false;
  bool tight_rect = true;
  bool exact = false;
  static Dcs08Options parse(const ParamValues& p) {
    Dcs08Options o;
    o.samples = p.integer("samples");
    o.base = p.choice("base") == "auto" ? 0 : std::stoi(p.choice("base"));
    o.max_targets = p.integer("targets");
    o.discrete = p.choice("coverage") == "discrete";
    o.sector_lut = p.integer("sector_lut");
    o.line_lut = p.integer("line_lut");
    o.byte_positions = p.choice("positions") == "byte";
    o.decorrelation = p.integer("decorrelation");
    o.seed = static_cast<uint64_t>(p.integer("seed"));
    o.interleave = p.boolean("interleave");
    if (o.interleave) o.decorrelation = 4;
    o.lift = p.number("lift");
    o.culling = p.boolean("culling");
    o.opacity_levels = p.integer("opacity_levels");
    o.per_sample = p.choice("lighting") == "per_sample";
    o.tight_rect = p.choice("wedges") == "tight";
    o.exact = p.choice("arithmetic") == "exact";
    return o;
  }
};

// Additive blending into the first `targets` colour targets, the others off.
raster::PipelineState counterWrites(raster::PipelineState s, int targets) {
  for (int t = 0; t < raster::kMaxColorTargets; ++t) {
    s.blend[t] = raster::BlendState::additive();
    if (t >= targets) s.color_write_mask[t] = 0;
  }
  return s;
}

// One light's counter targets, pattern textures and program settings.
// Textures point at surfaces held here, so it stays where it is built.
class CounterPasses {
 public:
  CounterPasses(const CounterPasses&) = delete;
  CounterPasses& operator=(const CounterPasses&) = delete;
  CounterPasses(VisibilityPass& pass, const Dcs08Options& o, const SamplePattern& pattern,
                const OpacityUnits& opacity)
      : pass_(pass),
        options_(o),
        opacity_(opacity),
        positions_(pass.visibility.width(), pass.visibility.height(), raster::ColorFormat::RGBA32F),
        lifted_depth_(pass.visibility.width(), pass.visibility.height(),
                      raster::DepthFormat::D32_FLOAT_S8_UINT),
        samples_(sampleTexture(pattern)),
        transforms_(decorrelationTexture(pattern)),
        positions_texture_(raster::Texture::tex2D(positions_)),
        samples_texture_(raster::Texture::tex1D(samples_)),
        transforms_texture_(raster::Texture::tex2D(transforms_)) {
    settings_.light = dcsLight<float>(pass.scene.lights[static_cast<size_t>(pass.light)]);
    settings_.samples = o.samples;
    settings_.byte_positions = o.byte_positions;
    settings_.discrete = o.discrete;
    settings_.positions = &positions_texture_;
    settings_.sample_points = &samples_texture_;
    settings_.transforms = pattern.tile > 0 ? &transforms_texture_ : nullptr;
    settings_.tile = std::max(pattern.tile, 1);
    settings_.opacity_levels = opacity.levels;
    pass.log.noteBuffer("receiver positions", positions_);
    pass.log.noteBuffer("sample positions", samples_);
    if (pattern.tile > 0) pass.log.noteBuffer("decorrelation tile", transforms_);
    pass.log.noteBuffer("lifted depth-stencil", lifted_depth_);
    if (o.discrete) buildEdgeLut(pattern);
    const Light& light = pass.scene.lights[static_cast<size_t>(pass.light)];
    if (hasEmission(light)) emissionTexture(light);
  }

  void receiverPositions();
  // A textured light's emission density as an R32F texture (the slides'
  // per-light LUT), which the resolve weighs each sample by.
  void emissionTexture(const Light& light);
  // The slides' edge LUT from the pattern (or the one built for it by an
  // earlier frame), its own pass so stats.json times it.
  void buildEdgeLut(const SamplePattern& pattern);
  // The hard volumes from the light centre counted at the lifted points,
  // into the stencil of a depth buffer of their own: each caster's volume
  // drawn once per unit of its opacity (INCR_WRAP adds one a draw).
  void countHardVolumes(const glm::dvec3& centre);
  int largestHardCount() const;
  const raster::DepthStencilSurface& liftedDepth() const { return lifted_depth_; }
  void allocateCounters(const CounterLayout& layout);
  void initialiseCounters();
  void drawHalves(const std::vector<DcsEdge>& edges, int half);
  void resolve(raster::ColorSurface& out);
  // Every sample lighting every receiver (DcsSampleLighting) into `out`,
  // each object drawn with its own shininess.
  void lightSamples(raster::ColorSurface& out);
  // V recombined over the interleaved tile (DcsInterleaveFilter).
  void filterInterleaved(const raster::ColorSurface& raw);
  void countInto(PassLog& log) const;
  std::vector<NamedBuffer> counterBuffers() const;

 private:
  raster::Framebuffer counterFramebuffer(bool with_depth) const {
    raster::Framebuffer fb = pass_.framebuffer;
    if (!with_depth) fb.depth_stencil = nullptr;
    for (size_t t = 0; t < counters_.size(); ++t)
      fb.color[t] = counters_[t].get();
    return fb;
  }

  VisibilityPass& pass_;
  const Dcs08Options& options_;
  const OpacityUnits& opacity_;
  raster::ColorSurface positions_;
  raster::DepthStencilSurface lifted_depth_;
  raster::ColorSurface samples_, transforms_, emission_{1, 1, raster::ColorFormat::R32F};
  raster::Texture positions_texture_, samples_texture_, transforms_texture_, emission_texture_;
  std::shared_ptr<const EdgeLut> lut_;
  std::vector<std::unique_ptr<raster::ColorSurface>> counters_;
  std::vector<raster::Texture> counter_textures_;
  shaders::DcsSettings settings_;
  std::array<uint64_t, shaders::kDcsCounts> counts_{};
  uint64_t halves_ = 0, eye_inside_ = 0;
};

void CounterPasses::emissionTexture(const Light& light) {
  const shaders::EmissionGrid<double> grid = emissionGrid(light);
  emission_ = raster::ColorSurface(grid.columns, grid.rows, raster::ColorFormat::R32F);
  for (int j = 0; j < grid.rows; ++j) {
    for (int i = 0; i < grid.columns; ++i) {
      const auto d = static_cast<float>(grid.cell(i, j));
      std::memcpy(emission_.row(j) + 4 * i, &d, 4);
    }
  }
  emission_texture_ = raster::Texture::tex2D(emission_);
  settings_.emission = &emission_texture_;
  pass_.log.noteBuffer("per-light emission LUT", emission_);
}

void CounterPasses::buildEdgeLut(const SamplePattern& pattern) {
  PassScope scope(pass_.log, "edge LUT");
  bool reused = false;
  lut_ = cachedEdgeLut(pattern, options_.sector_lut, options_.line_lut, pass_.device.threads(),
                       reused);
  pass_.log.count("edge_lut_reused", reused ? 1 : 0);
  settings_.tables = {&lut_->sector, &lut_->line_texture, lut_->line_range};
  for (int f = 0; f < 6; ++f)
    pass_.log.noteBuffer("edge LUT sector face " + std::to_string(f), *lut_->sector_faces[f]);
  pass_.log.noteBuffer("edge LUT line table", lut_->line);
  scope.end({});
}

void CounterPasses::receiverPositions() {
  PassScope scope(pass_.log, "receiver positions");
  positions_.clearColor(glm::vec4(0.0f));
  shaders::LiftedWorldPosition fs;
  fs.eye = glm::vec3(pass_.scene.camera.eye);
  fs.lift = static_cast<float>(options_.lift);
  drawReceivers(pass_, positions_, raster::PipelineState{}, fs);
  scope.end({{"positions", &positions_, nullptr}});
}

void CounterPasses::countHardVolumes(const glm::dvec3& centre) {
  lifted_depth_.clear(1.0f, 0);
  shaders::LiftedDepth fs;
  fs.positions = &positions_texture_;
  for (int i = 0; i < 16; ++i)
    fs.view_projection[i] = static_cast<float>(pass_.geometry.view_projection[i]);
  raster::PipelineState state;
  state.depth_stencil.depth_test = true;
  state.depth_stencil.depth_func = raster::CompareFunc::Always;
  state.depth_stencil.depth_write = true;
  raster::Framebuffer fb;
  fb.depth_stencil = &lifted_depth_;
  pass_.log.add(pass_.device.draw(fb, state, std::span<const glm::vec4>(shaders::fullScreenQuad()),
                                  shaders::ClipPositionVertex{}, fs));
  VisibilityPass lifted{pass_.scene,  pass_.geometry,    pass_.light,
                        pass_.device, pass_.framebuffer, pass_.visibility,
                        pass_.params, pass_.log,         pass_.direct};
  lifted.framebuffer.depth_stencil = &lifted_depth_;
  const VolumeCounting counting = chooseVolumeCounting(lifted, "auto", centre);
  ShadowVolumeStorage storage;
  prepareShadowVolumes(lifted, centre, 0.0, counting, storage);
  const raster::PipelineState volumes =
      stencilVolumeCountingPass(counting == VolumeCounting::ZPass);
  raster::BatchScope batch(pass_.device);
  for (size_t i = 0; i < storage.clip.size(); ++i) {
    for (int unit = 0; unit < opacity_.units[i]; ++unit) {
      pass_.device.draw(lifted.framebuffer, volumes, std::span<const glm::vec4>(storage.clip[i]),
                        std::span<const uint32_t>(storage.indices[i]),
                        shaders::ClipPositionVertex{}, raster::NullFragment{});
    }
  }
  pass_.log.add(batch.submit());
}

// The largest count the hard volumes left on a receiver (a reduction the
// slides read back to pick the counters' precision).
int CounterPasses::largestHardCount() const {
  const raster::DepthStencilSurface& ds = lifted_depth_;
  int largest = 0;
  for (int y = 0; y < ds.height(); ++y)
    for (int x = 0; x < ds.width(); ++x)
      if (positions_.texel(x, y).w != 0.0f) largest = std::max<int>(largest, ds.stencilAt(x, y));
  return largest;
}

void CounterPasses::allocateCounters(const CounterLayout& layout) {
  settings_.layout = layout.counters;
  settings_.targets = layout.targets;
  const int w = pass_.visibility.width(), h = pass_.visibility.height();
  for (int t = 0; t < layout.targets; ++t) {
    counters_.push_back(std::make_unique<raster::ColorSurface>(w, h, raster::ColorFormat::RGBA32F));
    counter_textures_.push_back(raster::Texture::tex2D(*counters_.back()));
    pass_.log.noteBuffer("DC buffer " + std::to_string(t), *counters_.back());
  }
}

// Every counter at the stencil's count, full screen (the stencil is a
// texture here, so the pass binds no depth-stencil surface).
void CounterPasses::initialiseCounters() {
  const raster::Texture stencil = raster::Texture::stencil2D(lifted_depth_);
  shaders::DcsInit fs;
  fs.stencil = &stencil;
  fs.layout = settings_.layout;
  fs.targets = settings_.targets;
  raster::PipelineState state;
  for (int t = settings_.targets; t < raster::kMaxColorTargets; ++t)
    state.color_write_mask[t] = 0;
  pass_.log.add(pass_.device.draw(counterFramebuffer(false), state,
                                  std::span<const glm::vec4>(shaders::fullScreenQuad()),
                                  shaders::ClipPositionVertex{}, fs));
}

void CounterPasses::drawHalves(const std::vector<DcsEdge>& edges, int half) {
  const CulledSolidStates states = culledSolidStates(
      [&](raster::PipelineState s) { return counterWrites(s, settings_.targets); });
  pass_.framebuffer.depth_stencil->clearStencil(0);
  std::vector<shaders::DcsEdgeConstants> constants(edges.size());
  std::vector<std::vector<glm::vec4>> clip(edges.size());
  const auto counts = std::make_unique<std::atomic<uint64_t>[]>(edges.size() * shaders::kDcsCounts);
  const raster::Framebuffer target = counterFramebuffer(true);
  raster::BatchScope batch(pass_.device);
  for (size_t i = 0; i < edges.size(); ++i) {
    const DcsEdge& e = edges[i];
    shaders::DcsEdgeConstants& c = constants[i];
    c.e0 = glm::vec3(e.a);
    c.e1 = glm::vec3(e.b);
    c.opacity = opacity_.units[static_cast<size_t>(e.object)];
    c.faces.count = e.faces.count;
    for (int f = 0; f < e.faces.count; ++f) {
      c.faces.planes[f] = glm::vec4(e.faces.planes[f]);
      c.faces.forward[f] = e.faces.forward[f];
    }
    const std::vector<WedgePlane> planes = e.wedge.halfPlanes(half);
    c.plane_count = static_cast<int>(std::min<size_t>(planes.size(), c.planes.size()));
    for (int p = 0; p < c.plane_count; ++p)
      c.planes[p] = glm::vec4(glm::vec3(planes[p].n), static_cast<float>(planes[p].d));
    const bool eye_inside = e.wedge.eye_inside[half];
    c.test_inside = !options_.culling || eye_inside;
    eye_inside_ += eye_inside;
    for (const glm::dvec3& q : e.wedge.halves[half])
      clip[i].push_back(pass_.geometry.toClip(glm::vec3(q)));
    shaders::DcsEdgeProgram fs;
    fs.settings = &settings_;
    fs.edge = &c;
    fs.counts = &counts[i * shaders::kDcsCounts];
    drawCulledSolid(pass_.device, pass_.framebuffer, target, states, options_.culling, eye_inside,
                    std::span<const glm::vec4>(clip[i]), fs);
  }
  pass_.log.add(batch.submit());
  for (size_t i = 0; i < edges.size(); ++i)
    for (int k = 0; k < shaders::kDcsCounts; ++k)
      counts_[k] += counts[i * shaders::kDcsCounts + k].load();
  halves_ += edges.size();
}

void CounterPasses::countInto(PassLog& log) const {
  log.count("half_wedges", halves_);
  log.count("halves_with_the_eye_inside", eye_inside_);
  log.count("half_fragments_shaded", counts_[shaders::kDcsShaded]);
  log.count("half_fragments_outside", counts_[shaders::kDcsOutside]);
  log.count("half_fragments_silent", counts_[shaders::kDcsSilent]);
  log.count("half_fragments_covering_no_sample", counts_[shaders::kDcsNoCover]);
  log.count("half_fragments_written", counts_[shaders::kDcsWritten]);
}

void CounterPasses::resolve(raster::ColorSurface& out) {
  std::array<std::atomic<uint64_t>, shaders::kDcsResolveCounts> counts{};
  shaders::DcsVisibility fs;
  for (size_t t = 0; t < counter_textures_.size(); ++t)
    fs.counters[t] = &counter_textures_[t];
  fs.settings = &settings_;
  fs.counts = counts.data();
  drawReceivers(pass_, out, raster::PipelineState{}, fs);
  if (settings_.emission != nullptr)
    pass_.log.count("pixels_with_no_emitting_sample", counts[shaders::kDcsDarkPixels].load());
  pass_.log.count("negative_channels", counts[shaders::kDcsNegativeChannels].load());
  pass_.log.count("channels_at_or_past_2^24", counts[shaders::kDcsInexactChannels].load());
}

void CounterPasses::lightSamples(raster::ColorSurface& out) {
  out.clearColor(glm::vec4(0.0f));
  shaders::DcsSampleLighting fs;
  for (size_t t = 0; t < counter_textures_.size(); ++t)
    fs.counters[t] = &counter_textures_[t];
  fs.settings = &settings_;
  fs.eye = glm::vec3(pass_.scene.camera.eye);
  raster::PipelineState equal;
  equal.depth_stencil.depth_test = true;
  equal.depth_stencil.depth_func = raster::CompareFunc::Equal;
  raster::Framebuffer fb = pass_.framebuffer;
  fb.color[0] = &out;
  for (size_t o = 0; o < pass_.scene.objects.size(); ++o) {
    const SceneObject& obj = pass_.scene.objects[o];
    if (!obj.receives) continue;
    fs.shininess = obj.material.shininess;
    pass_.log.add(pass_.device.draw(
        fb, equal, std::span<const shaders::LitVertex>(pass_.geometry.objects[o].corners),
        shaders::LitVertexProgram{}, fs));
  }
}

void CounterPasses::filterInterleaved(const raster::ColorSurface& raw) {
  const raster::Texture raw_texture = raster::Texture::tex2D(raw);
  shaders::DcsInterleaveFilter fs;
  fs.positions = &positions_texture_;
  fs.visibility = &raw_texture;
  fs.window = interleaveWindow<float>(pass_.scene, pass_.visibility.height());
  drawReceivers(pass_, pass_.visibility, raster::PipelineState{}, fs);
}

std::vector<NamedBuffer> CounterPasses::counterBuffers() const {
  std::vector<NamedBuffer> out;
  for (size_t t = 0; t < counters_.size(); ++t)
    out.push_back({"DC buffer " + std::to_string(t), counters_[t].get(), nullptr});
  return out;
}

// A point light over semi-opaque casters: the hard volumes in opacity
// units into the lifted points' stencil, then V = 1 - min(count, levels) /
// levels (DcsPointVisibility); the same passes for arithmetic=exact, as a
// point light's hard shadow has no rounding to turn off.
void semiOpaquePointLight(VisibilityPass& pass, const Dcs08Options& options,
                          const OpacityUnits& opacity) {
  const Light& light = pass.scene.lights[static_cast<size_t>(pass.light)];
  Dcs08Options o = options;
  o.samples = 1;
  o.discrete = false;  // no edge LUT: no edges
  const SamplePattern pattern = samplePattern(LightType::Sphere, 1, o.seed, false, 0);
  CounterPasses cp(pass, o, pattern, opacity);
  cp.receiverPositions();
  {
    PassScope umbra(pass.log, "hard shadow volumes from the light centre");
    cp.countHardVolumes(light.center);
    countOpacityUnits(pass.log, opacity);
    pass.log.count("largest_hard_count", static_cast<uint64_t>(cp.largestHardCount()));
    umbra.end({{"stencil", nullptr, &cp.liftedDepth()}});
  }
  PassScope resolve(pass.log, "visibility from the stencil's units");
  const raster::Texture stencil = raster::Texture::stencil2D(cp.liftedDepth());
  shaders::DcsPointVisibility fs;
  fs.stencil = &stencil;
  fs.levels = opacity.levels;
  drawReceivers(pass, pass.visibility, raster::PipelineState{}, fs);
  resolve.end({{"V", &pass.visibility, nullptr}});
}

// The passes of the emulated GPU (the header's list).
void emulatedPasses(VisibilityPass& pass, const Dcs08Options& o, const SamplePattern& pattern,
                    const OpacityUnits& opacity) {
  const Light& light = pass.scene.lights[static_cast<size_t>(pass.light)];
  CounterPasses cp(pass, o, pattern, opacity);
  cp.receiverPositions();
  CounterLayout layout;
  {
    PassScope umbra(pass.log, "hard shadow volumes from the light centre");
    cp.countHardVolumes(light.center);
    const int largest = cp.largestHardCount();
    // A sample sees at most one caster's units more than the centre across
    // one edge: the layout's "count + 1" becomes count + the largest q.
    layout = chooseCounterLayout(o.samples, o.max_targets, o.base, largest, opacity.largest);
    countOpacityUnits(pass.log, opacity);
    pass.log.count("largest_hard_count", static_cast<uint64_t>(largest));
    pass.log.count("counter_base", static_cast<uint64_t>(layout.counters.base()));
    pass.log.count("counters_per_channel", static_cast<uint64_t>(layout.counters.per_channel));
    pass.log.count("counter_targets", static_cast<uint64_t>(layout.targets));
    pass.log.note("counter_layout", layout.reason);
    umbra.end({{"stencil", nullptr, &cp.liftedDepth()}});
  }
  cp.allocateCounters(layout);
  {
    PassScope init(pass.log, "counters from the stencil");
    cp.initialiseCounters();
    init.end(cp.counterBuffers());
  }
  {
    PassScope halves(pass.log, "half-wedges (outer, then inner)");
    DcsEdgeStats stats;
    std::vector<DcsEdge> edges =
        dcsEdges(pass, softShadowLight(light), receiverBounds(pass.scene), {o.tight_rect}, stats);
    pass.log.count("edges_of_transparent_casters", std::erase_if(edges, [&](const DcsEdge& e) {
                     return opacity.units[static_cast<size_t>(e.object)] == 0;
                   }));
    cp.drawHalves(edges, 1);  // outer: the adding half
    cp.drawHalves(edges, 0);
    pass.log.count("potential_silhouette_edges", stats.potential);
    pass.log.count("silhouette_edges_from_the_centre", stats.from_centre);
    pass.log.count("radial_edges_dropped", stats.dropped_radial);
    pass.log.count("edges_through_light", stats.through_light);
    pass.log.count("edges_with_too_many_faces", stats.too_many_faces);
    cp.countInto(pass.log);
    halves.end(cp.counterBuffers());
  }
  if (!o.interleave) {
    PassScope resolve(pass.log, "visibility from the counters");
    cp.resolve(pass.visibility);
    resolve.end({{"V", &pass.visibility, nullptr}});
    if (o.per_sample) {
      PassScope lighting(pass.log, "per-sample direct lighting");
      *pass.direct = std::make_unique<raster::ColorSurface>(
          pass.visibility.width(), pass.visibility.height(), raster::ColorFormat::RGBA32F);
      pass.log.noteBuffer("direct light (diffuse, specular)", **pass.direct);
      cp.lightSamples(**pass.direct);
      lighting.end({{"direct", pass.direct->get(), nullptr}});
    }
    return;
  }
  raster::ColorSurface raw(pass.visibility.width(), pass.visibility.height(),
                           raster::ColorFormat::R32F);
  raw.clearColor(glm::vec4(1.0f));
  pass.log.noteBuffer("V before the interleave filter", raw);
  {
    PassScope resolve(pass.log, "visibility from the counters");
    cp.resolve(raw);
    resolve.end({{"V (interleaved)", &raw, nullptr}});
  }
  PassScope filter(pass.log, "interleaved filter");
  cp.filterInterleaved(raw);
  filter.end({{"V", &pass.visibility, nullptr}});
}

}  // namespace

void DepthComplexitySampling2008::computeVisibility(VisibilityPass& pass) const {
  const Light& light = pass.scene.lights[static_cast<size_t>(pass.light)];
  const Dcs08Options o = Dcs08Options::parse(pass.params);
  // A base or target count that cannot hold N counters is refused before any pass runs.
  (void)chooseCounterLayout(o.samples, o.max_targets, o.base, 0);
  if (o.per_sample && o.interleave)
    throw InputError(
        "dcs08: lighting=per_sample with interleave=true: the interleave filter recombines V, "
        "not per-sample light");
  if (o.per_sample && pass.direct == nullptr)
    throw InputError("dcs08: lighting=per_sample needs a render with a direct-light slot");
  // A point light is its own one sample: V from the hard count alone (and
  // per-sample lighting is the centre's lighting, so V's way).
  if (light.isPoint() && !pass.scene.hasSemiOpaqueCaster()) {
    pointLightFallback(pass, "shadow volumes (point light)");
    return;
  }
  if (light.isPoint()) {
    semiOpaquePointLight(pass, o, opacityUnits(pass.scene, o.opacity_levels));
    return;
  }
  const SamplePattern pattern =
      samplePattern(light.type, o.samples, o.seed, o.byte_positions && !o.exact, o.decorrelation);
  const OpacityUnits opacity = opacityUnits(pass.scene, o.opacity_levels);
  if (o.exact) {
    dcs08ExactTwin(pass, pattern, opacity, {{o.tight_rect}, o.lift, o.interleave, o.per_sample});
    return;
  }
  emulatedPasses(pass, o, pattern, opacity);
}

}  // namespace pipeline
