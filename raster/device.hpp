// The draw API of the emulated GPU. Device::draw runs one draw to
// completion: vertex stage (the vertex program once per vertex), primitive
// stage (assembly, clipping, setup, binning; submission order), and the tile
// stage (tiles in parallel on oneTBB workers, each tile's triangles in
// submission order) — or, inside a batch, records the draw for a tile-by-tile
// run at submitBatch(). Results are bit-identical for any thread count, tile
// size and batching. Invalid input is refused with raster::InvalidArgument
// before any buffer is touched. A Device runs one draw at a time: it is not
// for concurrent use from several threads.
#pragma once

#include <cstdint>
#include <memory>
#include <numeric>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "raster/bin.hpp"
#include "raster/counters.hpp"
#include "raster/draw_context.hpp"
#include "raster/error.hpp"
#include "raster/fragment.hpp"
#include "raster/pixel_trace.hpp"
#include "raster/precision_model.hpp"
#include "raster/primitive_stage.hpp"
#include "raster/rasterize_tile.hpp"
#include "raster/state.hpp"
#include "raster/surface.hpp"
#include "raster/texture.hpp"

namespace raster {

struct DeviceConfig {
  int threads = 0;                              // worker threads; 0 = all hardware threads
  int tile_size = kDefaultTileSize;             // power of two in [8, 256]
  bool counters = false;                        // fill DrawCounters (a separate inner loop)
  PrecisionModel precision = referenceModel();  // the arithmetic choices (precision_model.hpp)
  PixelTrace* trace = nullptr;                  // record one pixel's history (pixel_trace.hpp)
  // A batch runs its recorded draws once this many wait, so its memory stays
  // bounded (dcs08 records a draw per half-wedge: a million at 1M
  // triangles); any value >= 1 gives the same bytes and counters (0 is refused).
  int batch_run_draws = 4096;
};

// Starts the worker threads the devices of this process share, without
// waiting for them: a program that calls it before its own setup (reading a
// scene) does not pay for their creation in its first draw. threads as
// DeviceConfig::threads (0 = all).
void startWorkerThreads(int threads = 0);

class Device {
 public:
  explicit Device(DeviceConfig config = {});
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  const DeviceConfig& config() const { return config_; }
  // The scene object the following draws draw, for the pixel trace's rows
  // (empty: merged geometry, or none); nothing else reads it.
  void labelDraws(std::string object) {
    if (config_.trace != nullptr) config_.trace->setObject(std::move(object));
  }
  int threads() const { return config_.threads; }  // resolved: never 0

  // Indexed triangle list. The vertex program maps `const VIn&` to
  // VertexOutput<M> with M >= FS::traits.varyings.
  template <class VIn, class VS, FragmentProgram FS>
  DrawCounters draw(const Framebuffer& fb, const PipelineState& state,
                    std::span<const VIn> vertices, std::span<const uint32_t> indices, const VS& vs,
                    const FS& fs);

  // Deferred execution, as tile-based GPUs and llvmpipe do it: between
  // beginBatch() and submitBatch(), draw() runs its vertex and primitive
  // stages, records the draw and returns the primitive-stage counters;
  // submitBatch() runs every recorded draw tile by tile, in order, while the
  // tile is in cache, and returns the totals. The bytes are those of drawing
  // one by one (Determinism.BatchEqualsImmediateDraws). All draws of a batch
  // have one framebuffer size; a draw may not sample a surface an earlier draw
  // of the batch renders into, nor render into one an earlier draw samples.
  // Surfaces, textures and the programs' data must outlive submitBatch().
  // Every DeviceConfig::batch_run_draws draws the recorded ones run early;
  // each tile still sees every draw in order, so that changes no byte.
  void beginBatch();
  DrawCounters submitBatch();
  // Drops the open batch's draws not yet run (BatchScope, on an exception).
  void discardBatch() noexcept;
  // How many times this device has run a batch's recorded draws (early runs
  // and submits): what Determinism.BatchEqualsImmediateDraws checks.
  uint64_t batchRuns() const { return batch_runs_; }

  // Non-indexed triangle list: vertices 3k, 3k+1, 3k+2 form triangle k.
  template <class VIn, class VS, FragmentProgram FS>
  DrawCounters draw(const Framebuffer& fb, const PipelineState& state,
                    std::span<const VIn> vertices, const VS& vs, const FS& fs) {
    sequential_indices_.resize(vertices.size() - vertices.size() % 3);
    std::iota(sequential_indices_.begin(), sequential_indices_.end(), 0u);
    return draw(fb, state, vertices, std::span<const uint32_t>(sequential_indices_), vs, fs);
  }

 private:
  // Validates the draw and derives the tile workers' context (non-template).
  void prepare(const Framebuffer& fb, const PipelineState& state, const FragmentTraits& traits,
               std::span<const uint32_t> indices, size_t vertex_count);
  struct RecordedDraw {
    DrawContext ctx;
    PrimitiveBatch prims;
    TileBins bins;
    DrawCounters counters;  // primitive stage
    std::shared_ptr<const void> program;
    void (*run)(const RecordedDraw&, int tile, bool count, DrawCounters&) = nullptr;
  };
  // Refuses a draw that samples or renders what an earlier draw of the batch
  // renders or samples; record() refuses a framebuffer of another size.
  void checkBatchRules(const Framebuffer& fb, const std::vector<const Texture*>& sampled);
  void record(std::unique_ptr<RecordedDraw> draw, const Framebuffer& fb,
              const std::vector<const Texture*>& sampled);
  // A recorded draw to fill: a spare one (its buffers' capacity kept) swapped
  // with the device's primitive batch and bins, or a new one.
  std::unique_ptr<RecordedDraw> takeRecord();
  // Runs the recorded draws tile by tile, adds their counters and tiles to
  // the batch's and keeps the records as spares.
  void runRecorded();

  // Runs fn(user, i) for i in [0, tiles.size()), spread over the workers.
  void runTilesParallel(const std::vector<int>& tiles, void (*fn)(void*, int), void* user);

  DeviceConfig config_;
  struct Workers;  // the oneTBB arena, kept out of this header
  std::unique_ptr<Workers> workers_;
  std::vector<uint32_t> sequential_indices_;
  std::vector<float> vertex_buffer_;
  PrimitiveBatch batch_;
  TileBins bins_;
  DrawContext ctx_;
  WindowTransform transform_{};
  ClipPlanes planes_{};
  DrawCounters counters_;
  std::vector<DrawCounters> tile_counters_;
  bool batching_ = false;
  int draw_count_ = 0;
  std::vector<std::unique_ptr<RecordedDraw>> recorded_, spare_records_;
  uint64_t batch_draws_ = 0, batch_runs_ = 0;  // draws of the open batch; runs ever
  DrawCounters batch_counters_;                // of the draws already run
  std::vector<char> batch_tiles_;              // tiles the batch's run draws touched
  std::vector<const void*> batch_written_;     // distinct surfaces the batch renders into
  std::vector<const Texture*> batch_sampled_;  // distinct textures its programs sample
  int fb_width_ = 0, fb_height_ = 0;           // of the draw being prepared
  int batch_width_ = 0, batch_height_ = 0;
};

// A batch for the length of a scope, so beginBatch and submitBatch cannot
// fall out of step: begun here, run by submit(); a scope left without
// submit() (an exception on the way out) discards the recorded draws, so the
// device is never left inside a batch.
class BatchScope {
 public:
  explicit BatchScope(Device& device) : device_(device) { device_.beginBatch(); }
  ~BatchScope() {
    if (!submitted_) device_.discardBatch();
  }
  BatchScope(const BatchScope&) = delete;
  BatchScope& operator=(const BatchScope&) = delete;
  DrawCounters submit() {
    submitted_ = true;
    return device_.submitBatch();
  }

 private:
  Device& device_;
  bool submitted_ = false;
};

// One tile of a draw: the traced instantiation in the tile holding the
// traced pixel, else the counting or the plain one.
template <FragmentProgram FS>
void runTile(const DrawContext& ctx, int tile, const FS& fs, bool count, DrawCounters& c) {
  if (ctx.trace != nullptr) {
    const int ts = ctx.bins->tileSize();
    const int tx = ctx.trace->x(), ty = ctx.trace->y();
    if (tx >= 0 && ty >= 0 && tile == (ty / ts) * ctx.bins->tilesX() + tx / ts) {
      rasterizeTile<FS, true, true>(ctx, tile, fs, c);
      return;
    }
  }
  if (count) {
    rasterizeTile<FS, true>(ctx, tile, fs, c);
  } else {
    rasterizeTile<FS, false>(ctx, tile, fs, c);
  }
}

template <class VIn, class VS, FragmentProgram FS>
DrawCounters Device::draw(const Framebuffer& fb, const PipelineState& state,
                          std::span<const VIn> vertices, std::span<const uint32_t> indices,
                          const VS& vs, const FS& fs) {
  constexpr int N = FS::traits.varyings;
  using VOut = std::invoke_result_t<const VS&, const VIn&>;
  static_assert(std::tuple_size_v<decltype(VOut::varyings)> >= N,
                "the vertex program yields fewer varyings than the fragment program reads");
  std::vector<const Texture*> sampled;
  static_assert(
      !requires { fs.textures; },
      "a program lists what it samples in sampledTextures(), not a textures member");
  if constexpr (requires { fs.sampledTextures(); }) {
    for (const Texture* tex : fs.sampledTextures()) {
      if (tex == nullptr) continue;
      sampled.push_back(tex);
      for (int t = 0; t < kMaxColorTargets; ++t) {
        if (tex->reads(fb.color[t])) {
          throw InvalidArgument(
              "draw: the fragment program samples color target " + std::to_string(t) +
              ", which the draw also renders into (ping-pong between two surfaces)");
        }
      }
      if (tex->reads(fb.depth_stencil)) {
        throw InvalidArgument(
            "draw: the fragment program samples the depth-stencil target it renders into");
      }
    }
  }
  if (batching_) checkBatchRules(fb, sampled);
  prepare(fb, state, FS::traits, indices, vertices.size());

  // Vertex stage.
  constexpr int stride = 4 + N;
  vertex_buffer_.resize(vertices.size() * stride);
  for (size_t i = 0; i < vertices.size(); ++i) {
    const VOut o = vs(vertices[i]);
    float* d = &vertex_buffer_[i * stride];
    d[0] = o.position.x;
    d[1] = o.position.y;
    d[2] = o.position.z;
    d[3] = o.position.w;
    for (int k = 0; k < N; ++k)
      d[4 + k] = o.varyings[k];
  }

  // Primitive stage.
  counters_ = {};
  runPrimitiveStage(vertex_buffer_, stride, indices, transform_, planes_, batch_, bins_, counters_);
  ctx_.triangles = batch_.triangles.data();
  ctx_.varyings = batch_.varyings.data();
  ctx_.bins = &bins_;

  if (batching_) {
    std::unique_ptr<RecordedDraw> rec = takeRecord();
    rec->ctx = ctx_;
    rec->ctx.triangles = rec->prims.triangles.data();
    rec->ctx.varyings = rec->prims.varyings.data();
    rec->ctx.bins = &rec->bins;
    rec->counters = counters_;
    rec->program = std::make_shared<const FS>(fs);
    rec->run = [](const RecordedDraw& d, int tile, bool count, DrawCounters& c) {
      runTile(d.ctx, tile, *static_cast<const FS*>(d.program.get()), count, c);
    };
    record(std::move(rec), fb, sampled);
    return config_.counters ? counters_ : DrawCounters{};
  }

  // Tile stage.
  const std::vector<int> tiles = bins_.nonEmptyTiles();
  tile_counters_.assign(tiles.size(), DrawCounters{});
  struct Job {
    const DrawContext* ctx;
    const FS* fs;
    const std::vector<int>* tiles;
    DrawCounters* counters;
    bool count;
  } job{&ctx_, &fs, &tiles, tile_counters_.data(), config_.counters};
  runTilesParallel(
      tiles,
      [](void* user, int i) {
        const Job& j = *static_cast<const Job*>(user);
        runTile(*j.ctx, (*j.tiles)[i], *j.fs, j.count, j.counters[i]);
      },
      &job);

  if (!config_.counters) return DrawCounters{};
  counters_.tiles_touched = tiles.size();
  for (const DrawCounters& c : tile_counters_)
    counters_ += c;
  return counters_;
}

}  // namespace raster
