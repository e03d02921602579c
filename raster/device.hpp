// The draw API of the emulated GPU. Device::draw runs one draw to
// completion: vertex stage (the vertex program once per vertex), primitive
// stage (assembly, clipping, setup, binning; submission order), and the tile
// stage (tiles in parallel on oneTBB workers, each tile's triangles in
// submission order). Results are bit-identical for any thread count and tile
// size. Invalid input is refused with raster::InvalidArgument before any
// buffer is touched.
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
#include "raster/precision_model.hpp"
#include "raster/primitive_stage.hpp"
#include "raster/rasterize_tile.hpp"
#include "raster/state.hpp"
#include "raster/surface.hpp"

namespace raster {

struct DeviceConfig {
  int threads = 0;                              // worker threads; 0 = all hardware threads
  int tile_size = kDefaultTileSize;             // power of two in [8, 256]
  bool counters = false;                        // fill DrawCounters (a separate inner loop)
  PrecisionModel precision = referenceModel();  // the arithmetic choices (precision_model.hpp)
};

class Device {
 public:
  explicit Device(DeviceConfig config = {});
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  const DeviceConfig& config() const { return config_; }

  // Indexed triangle list. The vertex program maps `const VIn&` to
  // VertexOutput<M> with M >= FS::traits.varyings.
  template <class VIn, class VS, FragmentProgram FS>
  DrawCounters draw(const Framebuffer& fb, const PipelineState& state,
                    std::span<const VIn> vertices, std::span<const uint32_t> indices, const VS& vs,
                    const FS& fs);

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
               std::span<const uint32_t> indices, size_t vertex_count, int varying_count);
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
};

template <class VIn, class VS, FragmentProgram FS>
DrawCounters Device::draw(const Framebuffer& fb, const PipelineState& state,
                          std::span<const VIn> vertices, std::span<const uint32_t> indices,
                          const VS& vs, const FS& fs) {
  constexpr int N = FS::traits.varyings;
  using VOut = std::invoke_result_t<const VS&, const VIn&>;
  static_assert(std::tuple_size_v<decltype(VOut::varyings)> >= N,
                "the vertex program yields fewer varyings than the fragment program reads");
  if constexpr (requires { fs.textures; }) {
    for (const auto* tex : fs.textures) {
      if (tex == nullptr) continue;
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
  prepare(fb, state, FS::traits, indices, vertices.size(), N);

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
        if (j.count) {
          rasterizeTile<FS, true>(*j.ctx, (*j.tiles)[i], *j.fs, j.counters[i]);
        } else {
          rasterizeTile<FS, false>(*j.ctx, (*j.tiles)[i], *j.fs, j.counters[i]);
        }
      },
      &job);

  if (!config_.counters) return DrawCounters{};
  counters_.tiles_touched = tiles.size();
  for (const DrawCounters& c : tile_counters_)
    counters_ += c;
  return counters_;
}

}  // namespace raster
