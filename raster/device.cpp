#include "raster/device.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

namespace raster {

struct Device::Workers {
  explicit Workers(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

namespace {

int resolveThreads(int threads) {
  if (threads < 0) throw InvalidArgument("DeviceConfig.threads must be >= 0");
  return threads == 0 ? tbb::this_task_arena::max_concurrency() : threads;
}

bool isHizFunc(CompareFunc f) {
  return f != CompareFunc::Always && f != CompareFunc::NotEqual;
}

bool faceModifiesStencil(const StencilFaceState& f) {
  return f.write_mask != 0 && (f.fail != StencilOp::Keep || f.depth_fail != StencilOp::Keep ||
                               f.pass != StencilOp::Keep);
}

// [min, max] bounds on the stored value turned into keys (docs/precision.md,
// "Depth bounds"). For D24 the rule d/(2^24-1) in [min, max] is evaluated
// exactly as ceil(min * (2^24-1)) <= d <= floor(max * (2^24-1)).
void depthBoundsKeys(DepthFormat f, float lo, float hi, uint32_t& lo_key, uint32_t& hi_key) {
  if (f == DepthFormat::D24_UNORM_S8_UINT) {
    const double l = std::ceil(static_cast<double>(lo) * double{kDepth24Max});
    const double h = std::floor(static_cast<double>(hi) * double{kDepth24Max});
    lo_key = l <= 0.0 ? 0u : (l >= kDepth24Max ? kDepth24Max : static_cast<uint32_t>(l));
    hi_key = h < 0.0 ? 0u : (h >= kDepth24Max ? kDepth24Max : static_cast<uint32_t>(h));
    if (h < 0.0 || l > double{kDepth24Max}) lo_key = 1, hi_key = 0;  // nothing passes
  } else {
    // Stored D32F values are in [0, 1], +0 for -0 (clampDepth); non-negative
    // floats order as their bits, so a bound of -0 is +0's key (its own,
    // 0x80000000, would pass every stored value).
    lo_key = lo <= 0.0f ? 0u : std::bit_cast<uint32_t>(lo);
    hi_key = std::bit_cast<uint32_t>(hi + 0.0f);
    if (hi < 0.0f) lo_key = 1, hi_key = 0;
  }
}

}  // namespace

void startWorkerThreads(int threads) {
  const int n = resolveThreads(threads);
  // Never destroyed: its tasks may still run while the program exits.
  static auto* arena = new tbb::task_arena(tbb::task_arena::automatic);
  // One task per worker, each holding its thread a moment so that the next
  // task needs another: the arena asks for all of them.
  for (int i = 1; i < n; ++i) {
    arena->enqueue([] {
      const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
      while (std::chrono::steady_clock::now() < until) {
      }
    });
  }
}

Device::Device(DeviceConfig config) : config_(config) {
  config_.threads = resolveThreads(config.threads);
  if (config.tile_size < kMinTileSize || config.tile_size > kMaxTileSize ||
      !std::has_single_bit(static_cast<unsigned>(config.tile_size))) {
    throw InvalidArgument("DeviceConfig.tile_size " + std::to_string(config.tile_size) +
                          " is not a power of two in [8, 256]");
  }
  if (config.batch_run_draws < 1) {
    throw InvalidArgument("DeviceConfig.batch_run_draws " + std::to_string(config.batch_run_draws) +
                          " must be at least 1");
  }
  validateModel(config_.precision);
  workers_ = std::make_unique<Workers>(config_.threads);
}

Device::~Device() = default;

void Device::beginBatch() {
  if (batching_) throw InvalidArgument("beginBatch: a batch is already open");
  batching_ = true;
}

void Device::checkBatchRules(const Framebuffer& fb, const std::vector<const Texture*>& sampled) {
  for (const Texture* tex : sampled) {
    for (const void* w : batch_written_) {
      if (tex->reads(w)) {
        throw InvalidArgument(
            "draw: the program samples a surface an earlier draw of this batch "
            "renders into; submit the batch first");
      }
    }
  }
  std::array<const void*, kMaxColorTargets + 1> targets{};
  std::copy(fb.color.begin(), fb.color.end(), targets.begin());
  targets.back() = fb.depth_stencil;
  for (const void* t : targets) {
    for (const Texture* tex : batch_sampled_) {
      if (tex->reads(t)) {
        throw InvalidArgument(
            "draw: renders into a surface an earlier draw of this batch samples; "
            "submit the batch first");
      }
    }
  }
}

void Device::record(std::unique_ptr<RecordedDraw> draw, const Framebuffer& fb,
                    const std::vector<const Texture*>& sampled) {
  // prepare() has validated the framebuffer and set fb_width_, fb_height_.
  if (batch_draws_ > 0 && (fb_width_ != batch_width_ || fb_height_ != batch_height_)) {
    throw InvalidArgument("draw: the batch renders " + std::to_string(batch_width_) + "x" +
                          std::to_string(batch_height_) + " targets; this draw's are " +
                          std::to_string(fb_width_) + "x" + std::to_string(fb_height_));
  }
  batch_width_ = fb_width_;
  batch_height_ = fb_height_;
  // Kept as sets: a batch of many draws into the same targets with the same
  // textures (a wedge per silhouette edge) checks each new draw against the
  // few distinct surfaces, not against every earlier draw's.
  auto add = [](auto& set, auto* p) {
    if (p != nullptr && std::find(set.begin(), set.end(), p) == set.end()) set.push_back(p);
  };
  for (ColorSurface* c : fb.color)
    add(batch_written_, static_cast<const void*>(c));
  add(batch_written_, static_cast<const void*>(fb.depth_stencil));
  for (const Texture* t : sampled)
    add(batch_sampled_, t);
  recorded_.push_back(std::move(draw));
  ++batch_draws_;
  if (recorded_.size() >= static_cast<size_t>(config_.batch_run_draws)) runRecorded();
}

std::unique_ptr<Device::RecordedDraw> Device::takeRecord() {
  std::unique_ptr<RecordedDraw> rec;
  if (spare_records_.empty()) {
    rec = std::make_unique<RecordedDraw>();
  } else {
    rec = std::move(spare_records_.back());
    spare_records_.pop_back();
  }
  std::swap(rec->prims, batch_);
  std::swap(rec->bins, bins_);
  return rec;
}

void Device::discardBatch() noexcept {
  batching_ = false;
  recorded_.clear();
  batch_written_.clear();
  batch_sampled_.clear();
  batch_draws_ = 0;
  batch_counters_ = {};
  batch_tiles_.clear();
}

void Device::runRecorded() {
  if (recorded_.empty()) return;
  ++batch_runs_;
  const TileBins& grid = recorded_.front()->bins;
  batch_tiles_.resize(static_cast<size_t>(grid.tilesX()) * grid.tilesY(), 0);
  std::vector<char> used(batch_tiles_.size(), 0);
  for (const auto& d : recorded_) {
    for (size_t t = 0; t < used.size(); ++t)
      used[t] |= static_cast<char>(!d->bins.bin(static_cast<int>(t)).empty());
  }
  std::vector<int> tiles;
  for (size_t t = 0; t < used.size(); ++t) {
    if (used[t]) tiles.push_back(static_cast<int>(t));
    batch_tiles_[t] |= used[t];
  }
  tile_counters_.assign(tiles.size(), DrawCounters{});
  struct Job {
    const std::vector<std::unique_ptr<RecordedDraw>>* draws;
    const std::vector<int>* tiles;
    DrawCounters* counters;
    bool count;
  } job{&recorded_, &tiles, tile_counters_.data(), config_.counters};
  runTilesParallel(
      tiles,
      [](void* user, int i) {
        const Job& j = *static_cast<const Job*>(user);
        const int tile = (*j.tiles)[i];
        for (const auto& d : *j.draws) {
          if (!d->bins.bin(tile).empty()) d->run(*d, tile, j.count, j.counters[i]);
        }
      },
      &job);
  if (config_.counters) {
    for (const auto& d : recorded_)
      batch_counters_ += d->counters;
    for (const DrawCounters& c : tile_counters_)
      batch_counters_ += c;
  }
  // The records' buffers are reused by the next draws; the programs, which
  // may hold references into the caller's data, are let go now.
  for (auto& d : recorded_) {
    d->program.reset();
    spare_records_.push_back(std::move(d));
  }
  recorded_.clear();
}

DrawCounters Device::submitBatch() {
  if (!batching_) throw InvalidArgument("submitBatch: no batch is open");
  runRecorded();
  DrawCounters total;
  if (config_.counters && batch_draws_ > 0) {
    total = batch_counters_;
    total.tiles_touched =
        static_cast<uint64_t>(std::count(batch_tiles_.begin(), batch_tiles_.end(), char{1}));
  }
  discardBatch();
  return total;
}

void Device::runTilesParallel(const std::vector<int>& tiles, void (*fn)(void*, int), void* user) {
  const int n = static_cast<int>(tiles.size());
  if (config_.threads == 1 || n <= 1) {
    for (int i = 0; i < n; ++i)
      fn(user, i);
    return;
  }
  // Each index is one tile; which worker runs it cannot change any result.
  workers_->arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int>(0, n, 1),
        [&](const tbb::blocked_range<int>& r) {
          for (int i = r.begin(); i != r.end(); ++i)
            fn(user, i);
        },
        tbb::simple_partitioner());
  });
}

namespace {

// The checks a draw's inputs pass before anything runs: state, indices,
// one size for every bound surface (returned), a target for every written
// output.
std::pair<int, int> validateDraw(const Framebuffer& fb, const PipelineState& state,
                                 const FragmentTraits& traits, std::span<const uint32_t> indices,
                                 size_t vertex_count) {
  validateState(state);
  if (indices.size() % 3 != 0) {
    throw InvalidArgument("draw: index count " + std::to_string(indices.size()) +
                          " is not a multiple of 3");
  }
  for (size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] >= vertex_count) {
      throw InvalidArgument("draw: index " + std::to_string(i) + " = " +
                            std::to_string(indices[i]) + " is out of range (" +
                            std::to_string(vertex_count) + " vertices)");
    }
  }
  int width = 0, height = 0;
  auto bindSize = [&](int w, int h, const std::string& what) {
    if (width == 0) {
      width = w, height = h;
    } else if (w != width || h != height) {
      throw InvalidArgument("draw: " + what + " is " + std::to_string(w) + "x" + std::to_string(h) +
                            ", other targets are " + std::to_string(width) + "x" +
                            std::to_string(height));
    }
  };
  for (int t = 0; t < kMaxColorTargets; ++t) {
    if (fb.color[t] != nullptr) {
      bindSize(fb.color[t]->width(), fb.color[t]->height(), "color target " + std::to_string(t));
    }
  }
  if (fb.depth_stencil != nullptr) {
    bindSize(fb.depth_stencil->width(), fb.depth_stencil->height(), "depth-stencil target");
  }
  if (width == 0) throw InvalidArgument("draw: no render target is bound");
  for (int t = 0; t < traits.color_targets; ++t) {
    if (fb.color[t] == nullptr && state.color_write_mask[t] != 0) {
      throw InvalidArgument("draw: the fragment program writes color target " + std::to_string(t) +
                            " but none is bound");
    }
  }
  return {width, height};
}

// Viewport and rasterizer state as the primitive stage's window transform.
WindowTransform windowTransform(const Framebuffer& fb, const PipelineState& state, int width,
                                int height) {
  const Viewport& vp = state.viewport;
  const int vw = vp.width == 0 ? width : vp.width;
  const int vh = vp.height == 0 ? height : vp.height;
  const bool zero_to_one = state.rasterizer.clip_depth == ClipDepth::ZeroToOne;
  WindowTransform t{};
  t.sx = 0.5f * static_cast<float>(vw);
  t.tx = static_cast<float>(vp.x) + t.sx;
  t.sy = -0.5f * static_cast<float>(vh);
  t.ty = static_cast<float>(vp.y) - t.sy;
  t.sz = zero_to_one ? vp.max_depth - vp.min_depth : 0.5f * (vp.max_depth - vp.min_depth);
  t.tz = zero_to_one ? vp.min_depth : 0.5f * (vp.max_depth + vp.min_depth);
  t.min_depth = std::min(vp.min_depth, vp.max_depth);
  t.max_depth = std::max(vp.min_depth, vp.max_depth);
  t.area_x0 = std::max(vp.x, 0);
  t.area_y0 = std::max(vp.y, 0);
  t.area_x1 = std::min(vp.x + vw, width);
  t.area_y1 = std::min(vp.y + vh, height);
  t.depth_format = fb.depth_stencil ? fb.depth_stencil->format() : DepthFormat::D24_UNORM_S8_UINT;
  t.has_depth = fb.depth_stencil != nullptr;
  t.cull = state.rasterizer.cull;
  t.front_face = state.rasterizer.front_face;
  t.depth_bias = state.rasterizer.depth_bias;
  t.slope_scaled_depth_bias = state.rasterizer.slope_scaled_depth_bias;
  t.depth_bias_clamp = state.rasterizer.depth_bias_clamp;
  return t;
}

// The guard band in NDC: window x in [-G, G] <=> ndc in [(-G - tx)/sx, (G - tx)/sx].
ClipPlanes clipPlanes(const WindowTransform& t, const RasterizerState& r) {
  const float g = static_cast<float>(kGuardBandPixels);
  ClipPlanes p{};
  p.x_min = (-g - t.tx) / t.sx;
  p.x_max = (g - t.tx) / t.sx;
  p.y_min = (g - t.ty) / t.sy;  // sy < 0 flips the order
  p.y_max = (-g - t.ty) / t.sy;
  p.clip_depth = r.clip_depth;
  p.depth_clamp = r.depth_clamp;
  return p;
}

// Each colour target's surface, mask, blend and model; integer targets
// refuse blend factors other than One and Zero.
void bindTargets(DrawContext& c, const Framebuffer& fb, const PipelineState& state,
                 const FragmentTraits& traits, const PrecisionModel& model) {
  for (int k = 0; k < kMaxColorTargets; ++k) {
    TargetContext& tc = c.target[k];
    tc.surface = k < traits.color_targets ? fb.color[k] : nullptr;
    tc.write_mask = state.color_write_mask[k];
    tc.blend = state.blend[k];
    tc.constant = glm::vec4(state.blend_constant[0], state.blend_constant[1],
                            state.blend_constant[2], state.blend_constant[3]);
    tc.model = model;
    if (tc.surface != nullptr && isIntegerFormat(tc.surface->format())) {
      c.integer_targets = true;
      if (!integerBlendSupported(tc.blend)) {
        throw InvalidArgument("draw: color target " + std::to_string(k) + " is " +
                              formatInfo(tc.surface->format()).name +
                              ": integer blending takes only the factors One and Zero");
      }
    }
  }
}

// Depth, stencil, depth bounds and scissor as the tile stage reads them.
// Without a depth-stencil surface the tests pass and nothing is written (GL).
void bindDepthStencil(DrawContext& c, const Framebuffer& fb, const PipelineState& state,
                      const WindowTransform& t) {
  const DepthStencilState& d = state.depth_stencil;
  DepthStencilSurface* ds = fb.depth_stencil;
  c.depth_stencil = ds;
  c.depth_format = t.depth_format;
  c.depth_test = ds != nullptr && d.depth_test;
  c.depth_write = c.depth_test && d.depth_write;
  c.depth_func = d.depth_func;
  c.stencil_test = ds != nullptr && d.stencil_test;
  c.stencil_face[0] = d.back;
  c.stencil_face[1] = d.front;
  c.depth_bounds_test = ds != nullptr && d.depth_bounds_test;
  if (c.depth_bounds_test) {
    depthBoundsKeys(c.depth_format, d.depth_bounds_min, d.depth_bounds_max, c.depth_bounds_min_key,
                    c.depth_bounds_max_key);
  }
  const RasterizerState& r = state.rasterizer;
  c.scissor = r.scissor_enable;
  c.scissor_x0 = r.scissor.x;
  c.scissor_y0 = r.scissor.y;
  c.scissor_x1 = r.scissor.x + r.scissor.width;
  c.scissor_y1 = r.scissor.y + r.scissor.height;
  c.min_depth = t.min_depth;
  c.max_depth = t.max_depth;
}

// A stencil op in the affine form the block path applies (draw_context.hpp),
// where it has one.
bool affineStencilOp(StencilOp op, uint8_t ref, DrawContext::AffineStencilOp& out) {
  switch (op) {
    case StencilOp::Keep:
      out = {0xff, 0, 0};
      return true;
    case StencilOp::Zero:
      out = {0, 0, 0};
      return true;
    case StencilOp::Replace:
      out = {0, ref, 0};
      return true;
    case StencilOp::Invert:
      out = {0xff, 0xff, 0};
      return true;
    case StencilOp::IncrWrap:
      out = {0xff, 0, 1};
      return true;
    case StencilOp::DecrWrap:
      out = {0xff, 0, 0xff};
      return true;
    default:
      return false;
  }
}

// Which paths the tile stage may take: early tests, hierarchical-depth
// rejection per face, and the vectorized block path of NullFragment draws
// (rasterize_tile.hpp).
void chooseFastPaths(DrawContext& c, const DepthStencilState& d, const FragmentTraits& traits) {
  const bool stencil_effects =
      c.stencil_test && (faceModifiesStencil(d.front) || faceModifiesStencil(d.back));
  c.early_tests =
      !traits.writes_depth && (!traits.may_discard || (!c.depth_write && !stencil_effects));
  for (int face = 0; face < 2; ++face) {
    const StencilFaceState& f = c.stencil_face[face];
    const bool stencil_quiet = !c.stencil_test || f.write_mask == 0 ||
                               (f.fail == StencilOp::Keep && f.depth_fail == StencilOp::Keep);
    c.hiz_reject[face] = c.depth_test && d.hierarchical_depth && !traits.writes_depth &&
                         isHizFunc(d.depth_func) && stencil_quiet;
    bool block = c.early_tests && !c.depth_bounds_test;
    if (c.stencil_test) {
      block = block && f.func == CompareFunc::Always &&
              affineStencilOp(f.pass, f.ref, c.stencil_pass_op[face]) &&
              affineStencilOp(f.depth_fail, f.ref, c.stencil_zfail_op[face]);
    }
    c.block_path[face] = block && c.depth_stencil != nullptr;
    c.quiet_tests[face] = c.early_tests && !c.depth_bounds_test && c.depth_stencil != nullptr &&
                          (c.depth_test || c.stencil_test) &&
                          (!c.stencil_test || !faceModifiesStencil(f));
  }
}

}  // namespace

void Device::prepare(const Framebuffer& fb, const PipelineState& state,
                     const FragmentTraits& traits, std::span<const uint32_t> indices,
                     size_t vertex_count) {
  std::tie(fb_width_, fb_height_) = validateDraw(fb, state, traits, indices, vertex_count);
  transform_ = windowTransform(fb, state, fb_width_, fb_height_);
  planes_ = clipPlanes(transform_, state.rasterizer);
  bins_.reset(fb_width_, fb_height_, config_.tile_size);
  batch_.clear();

  ctx_ = DrawContext{};
  ctx_.model = &config_.precision;
  ctx_.trace = config_.trace;
  ctx_.draw_index = draw_count_++;
  if (config_.trace != nullptr) config_.trace->bindDraw(ctx_.draw_index);
  bindTargets(ctx_, fb, state, traits, config_.precision);
  bindDepthStencil(ctx_, fb, state, transform_);
  chooseFastPaths(ctx_, state.depth_stencil, traits);
}

}  // namespace raster
