// The tile rasterizer: one worker, one tile, its bin's triangles in
// submission order. Per triangle and 8x8 block: the coverage mask
// (block_coverage.hpp), the whole-block rejections (scissor, hierarchical
// depth, depth bounds), then the block's shading: the vectorized
// depth/stencil path of NullFragment draws, the colour-only path, the row
// path of programs with a row form (early tests per sample, then the
// program over a row's eight lanes), or per sample the early or late
// depth/stencil tests around the fragment program;
// the outputs are staged per block and merged into each target once.
// Instantiated per fragment program, counting mode and trace policy
// (tile_trace.hpp); nothing here is virtual.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <type_traits>

#include "raster/bin.hpp"
#include "raster/blend_target.hpp"
#include "raster/block_coverage.hpp"
#include "raster/counters.hpp"
#include "raster/depth_stencil_block.hpp"
#include "raster/draw_context.hpp"
#include "raster/fragment.hpp"
#include "raster/fragment_lanes.hpp"
#include "raster/surface.hpp"
#include "raster/tile_trace.hpp"

namespace raster {
namespace detail {

// Outputs staged per block, then merged into each target once (blend_target.hpp).
template <int T>
struct StagedBlock {
  glm::vec4 color[std::max(T, 1)][64];  // at least one row, so T = 0 compiles
  glm::ivec4 icolor[std::max(T, 1)][64];
  uint64_t mask = 0;

  void stage(const DrawContext& ctx, int bit, const FragmentOutput<T>& out) {
    for (int t = 0; t < T; ++t) {
      color[t][bit] = out.color[t];
      if (ctx.integer_targets) icolor[t][bit] = out.icolor[t];
    }
    mask |= uint64_t{1} << bit;
  }
  // The lanes of `lanes` (row j's bits) from a row-form program.
  void stageRow(int j, unsigned lanes, const FragmentLanesOutput<T>& out) {
    static_assert(sizeof(glm::vec4) == 4 * sizeof(float));
    if (lanes == 0xffu) {
      for (int t = 0; t < T; ++t) {
        const simd::f8 c[4] = {out.color[t][0], out.color[t][1], out.color[t][2], out.color[t][3]};
        simd::storeInterleaved(c, &color[t][8 * j]);
      }
      mask |= uint64_t{0xff} << (8 * j);
      return;
    }
    for (unsigned m = lanes; m != 0; m &= m - 1) {
      const int k = std::countr_zero(m);
      for (int t = 0; t < T; ++t) {
        const auto& c = out.color[t];
        color[t][8 * j + k] = glm::vec4(c[0][k], c[1][k], c[2][k], c[3][k]);
      }
    }
    mask |= uint64_t{lanes} << (8 * j);
  }
  void merge(const DrawContext& ctx, int ox, int oy) {
    for (int t = 0; t < T; ++t)
      writeTargetBlock(ctx.target[t], ox, oy, mask, color[t], icolor[t]);
  }
};

// The whole-block rejections after coverage: scissor, then (counting) the
// hierarchical depth test, then depth bounds against the block's stored
// range. False when nothing of the block is left.
template <bool kCount, class Trace>
bool blockSurvivesRejection(const DrawContext& ctx, const TriangleWalk& w, BlockPart& b,
                            DrawCounters& cnt, Trace& trace) {
  if (ctx.scissor) {
    const int sx0 = std::max(b.x0, ctx.scissor_x0), sx1 = std::min(b.x1, ctx.scissor_x1 - 1);
    const int sy0 = std::max(b.y0, ctx.scissor_y0), sy1 = std::min(b.y1, ctx.scissor_y1 - 1);
    const uint64_t keep =
        (sx0 > sx1 || sy0 > sy1) ? 0 : rectMask(sx0 - b.ox, sy0 - b.oy, sx1 - b.ox, sy1 - b.oy);
    if constexpr (kCount) cnt.fragments_scissor += std::popcount(b.mask & ~keep);
    trace.dropOutside(keep, FragmentFate::Scissor);
    b.mask &= keep;
    if (b.mask == 0) return false;
  }
  if constexpr (kCount) {
    // Counting: the test the plain path makes before coverage, after the
    // coverage it must count.
    if (hizRejectsBlock(ctx, w, b)) {
      ++cnt.blocks_hiz_rejected;
      cnt.fragments_hiz += std::popcount(b.mask);
      trace.rejectBlock(FragmentFate::HiZ);
      return false;
    }
  }
  const DepthStencilSurface* ds = ctx.depth_stencil;
  if (ctx.depth_bounds_test && (ds->blockMax(b.bx, b.by) < ctx.depth_bounds_min_key ||
                                ds->blockMin(b.bx, b.by) > ctx.depth_bounds_max_key)) {
    if constexpr (kCount) cnt.fragments_depth_bounds += std::popcount(b.mask);
    trace.rejectBlock(FragmentFate::DepthBounds);
    return false;
  }
  return true;
}

// The depth of every covered row's samples (when zs is non-null) and their
// keys (when the draw tests depth), vectorized.
inline void blockDepth(const DrawContext& ctx, const SetupTriangle& tri, const TriangleWalk& w,
                       const BlockPart& b, float* zs, uint32_t* keys) {
  unsigned row_mask = 0;
  for (int j = 0; j < 8; ++j)
    row_mask |= (((b.mask >> (8 * j)) & 0xffu) != 0 ? 1u : 0u) << j;
  interpolateBlockDepth(tri, b.e_origin[1], b.e_origin[2], w.step_x[1], w.step_y[1], w.step_x[2],
                        w.step_y[2], row_mask, ctx.min_depth, ctx.max_depth, ctx.depth_format, zs,
                        ctx.depth_test ? keys : nullptr);
}

// A NullFragment draw whose stencil ops are affine and whose block lies
// inside the surface: every sample's tests at once (depth_stencil_block.hpp).
// False when the block must take the per-sample path.
template <bool kCount>
bool nullBlockPath(const DrawContext& ctx, const TriangleWalk& w, const BlockPart& b,
                   const uint32_t* keys, DrawCounters& cnt) {
  if (!ctx.block_path[w.face]) return false;  // implies a depth-stencil surface
  DepthStencilSurface& ds = *ctx.depth_stencil;
  if (b.ox + kBlockSize > ds.width() || b.oy + kBlockSize > ds.height()) return false;
  const uint64_t passed = depthStencilBlock(ctx, w.face, ds, b.ox, b.oy, b.mask, keys);
  if constexpr (kCount) {
    const int n_passed = std::popcount(passed);
    cnt.fragments_early_depth += std::popcount(b.mask) - n_passed;
    cnt.fragments_shaded += n_passed;
    cnt.fragments_written += n_passed;
  }
  return true;
}

// A block inside the surface whose tests change nothing (quiet_tests): every
// covered sample's early tests at once, the failures counted as the
// per-sample tests count them, and the block's mask cut to the samples that
// pass, which are then shaded untested (`pretested`). False when none passes.
template <bool kCount>
bool blockPassesQuietTests(const DrawContext& ctx, const TriangleWalk& w, BlockPart& b,
                           const uint32_t* keys, DrawCounters& cnt, bool& pretested) {
  const DepthStencilSurface& ds = *ctx.depth_stencil;
  if (b.ox + kBlockSize > ds.width() || b.oy + kBlockSize > ds.height()) return true;
  const EarlyTestMasks t = earlyTestsBlock(ctx, w.face, ds, b.ox, b.oy, b.mask, keys);
  if constexpr (kCount) {
    cnt.fragments_early_stencil += std::popcount(t.stencil_failed);
    cnt.fragments_early_depth += std::popcount(t.depth_failed);
  }
  b.mask = t.passed;
  pretested = true;
  return t.passed != 0;
}

// The row form's input for the lanes `pass` of block row j, without varyings.
template <int N>
FragmentLanes<N> rowInput(const DrawContext& ctx, const SetupTriangle& tri, const BlockPart& b,
                          int j, unsigned pass, const float* zs) {
  FragmentLanes<N> in;
  in.model = ctx.model;
  in.x = b.ox;
  in.y = b.oy + j;
  in.mask = pass;
  in.z = zs != nullptr ? simd::load<simd::f8>(zs + 8 * j) : simd::f8{};
  in.front_facing = tri.front_facing;
  in.primitive = tri.primitive;
  return in;
}

// Colour-only draws (no depth, stencil or bounds test, no varyings): shade
// every covered sample and stage its outputs, a row at a time where the
// program has the row form.
template <FragmentProgram FS, bool kCount>
void shadeColourOnly(const DrawContext& ctx, const SetupTriangle& tri, const BlockPart& b,
                     const float* zs, const FS& fs, StagedBlock<FS::traits.color_targets>& staged,
                     DrawCounters& cnt) {
  constexpr int T = FS::traits.color_targets;
  if constexpr (kCount) {
    cnt.fragments_shaded += std::popcount(b.mask);
    cnt.fragments_written += std::popcount(b.mask);
  }
  if constexpr (LaneFragmentProgram<FS>) {
    if (!ctx.integer_targets) {
      for (int j = 0; j < 8; ++j) {
        const unsigned row = static_cast<unsigned>(b.mask >> (8 * j)) & 0xffu;
        if (row == 0) continue;
        FragmentLanesOutput<T> out;
        fs(rowInput<0>(ctx, tri, b, j, row, zs), out);
        staged.stageRow(j, row, out);
      }
      return;
    }
  }
  for (uint64_t m = b.mask; m != 0; m &= m - 1) {
    const int bit = std::countr_zero(m);
    FragmentInput<0> in;
    in.model = ctx.model;
    in.x = b.ox + (bit & 7);
    in.y = b.oy + (bit >> 3);
    in.z = zs != nullptr ? zs[bit] : 0.0f;
    in.front_facing = tri.front_facing;
    in.primitive = tri.primitive;
    FragmentOutput<T> out;
    fs(in, out);
    staged.stage(ctx, bit, out);
  }
}

enum class TestFate { Pass, StencilFail, DepthFail };

// Stencil then depth for one sample, with their side effects on the
// stencil buffer.
inline TestFate depthStencilTests(const DrawContext& ctx, const StencilFaceState& sf, uint32_t key,
                                  const uint32_t* depth_px, uint8_t* stencil_px) {
  if (ctx.stencil_test) {
    const uint8_t s = *stencil_px;
    if (!stencilTest(sf, s)) {
      *stencil_px = applyStencilOp(sf.fail, s, sf.ref, sf.write_mask);
      return TestFate::StencilFail;
    }
  }
  if (ctx.depth_test && !compare(ctx.depth_func, key, *depth_px)) {
    if (ctx.stencil_test)
      *stencil_px = applyStencilOp(sf.depth_fail, *stencil_px, sf.ref, sf.write_mask);
    return TestFate::DepthFail;
  }
  if (ctx.stencil_test) *stencil_px = applyStencilOp(sf.pass, *stencil_px, sf.ref, sf.write_mask);
  return TestFate::Pass;
}

inline FragmentFate traceFate(TestFate fate, bool early) {
  if (fate == TestFate::DepthFail)
    return early ? FragmentFate::EarlyDepth : FragmentFate::LateDepth;
  return early ? FragmentFate::EarlyStencil : FragmentFate::LateStencil;
}

// One sample through the program and the tests, early or late as the draw
// allows; true when it passed (its depth is written, its outputs in `out`).
template <FragmentProgram FS, bool kCount, class Trace>
bool shadeSample(const DrawContext& ctx, const SetupTriangle& tri, const TriangleWalk& w,
                 const BlockPart& b, int bit, const float* zs, const uint32_t* keys, const FS& fs,
                 FragmentOutput<FS::traits.color_targets>& out, DrawCounters& cnt, Trace& trace,
                 bool pretested) {
  constexpr FragmentTraits kTraits = FS::traits;
  constexpr int N = kTraits.varyings;
  const int i = bit & 7, j = bit >> 3;
  const int x = b.ox + i, y = b.oy + j;
  DepthStencilSurface* ds = ctx.depth_stencil;
  uint32_t* depth_px = ds != nullptr ? ds->depthRow(y) + x : nullptr;
  uint8_t* stencil_px = ds != nullptr ? ds->stencilRow(y) + x : nullptr;
  const bool traced = trace.is(bit);
  if (traced) trace.start();
  if (ctx.depth_bounds_test &&
      (*depth_px < ctx.depth_bounds_min_key || *depth_px > ctx.depth_bounds_max_key)) {
    if constexpr (kCount) ++cnt.fragments_depth_bounds;
    if (traced) trace.finish(FragmentFate::DepthBounds);
    return false;
  }

  FragmentInput<N> in;
  in.model = ctx.model;
  in.x = x;
  in.y = y;
  in.front_facing = tri.front_facing;
  in.primitive = tri.primitive;
  in.z = zs != nullptr ? zs[bit] : 0.0f;
  uint32_t key = ctx.depth_test ? keys[bit] : 0;
  auto shade = [&]() -> bool {
    if constexpr (N > 0) {
      int64_t e[3];  // unbiased edge values: only varyings need them
      for (int k = 0; k < 3; ++k)
        e[k] = b.e_origin[k] + w.step_x[k] * i + w.step_y[k] * j;
      interpolateVaryings<N>(tri, ctx.varyings, e[0], e[1], e[2], in.varyings);
    }
    out = {};  // what the program leaves unwritten is 0
    fs(in, out);
    if constexpr (kCount) ++cnt.fragments_shaded;
    if (traced) trace.shaded(out);
    if constexpr (kTraits.may_discard) {
      if (out.discard) {
        if constexpr (kCount) ++cnt.fragments_discarded;
        if (traced) trace.finish(FragmentFate::Discarded);
        return false;
      }
    }
    return true;
  };

  const StencilFaceState& sf = ctx.stencil_face[w.face];
  if (ctx.early_tests) {
    const TestFate fate =
        pretested ? TestFate::Pass : depthStencilTests(ctx, sf, key, depth_px, stencil_px);
    if (fate != TestFate::Pass) {
      if constexpr (kCount)
        ++(fate == TestFate::DepthFail ? cnt.fragments_early_depth : cnt.fragments_early_stencil);
      if (traced) trace.finish(traceFate(fate, true));
      return false;
    }
    if (!shade()) return false;
  } else {
    if (!shade()) return false;
    if constexpr (kTraits.writes_depth) {
      in.z = clampDepth(out.depth, ctx.min_depth, ctx.max_depth);
      if (ctx.depth_test) key = depthKey(ctx.depth_format, in.z);
    }
    const TestFate fate = depthStencilTests(ctx, sf, key, depth_px, stencil_px);
    if (fate != TestFate::Pass) {
      if constexpr (kCount)
        ++(fate == TestFate::DepthFail ? cnt.fragments_late_depth : cnt.fragments_late_stencil);
      if (traced) {
        trace.passed(in.z);  // the depth it was tested at
        trace.finish(traceFate(fate, false));
      }
      return false;
    }
  }
  if (ctx.depth_write) *depth_px = key;
  if constexpr (kCount) ++cnt.fragments_written;
  if (traced) {
    trace.passed(in.z);
    if constexpr (kTraits.color_targets == 0) trace.finish(FragmentFate::Written);
  }
  return true;
}

// The early tests of one covered sample (depth bounds, stencil, depth), with
// their stencil side effects and counters; true when it goes on to be shaded.
template <bool kCount>
bool sampleSurvivesEarlyTests(const DrawContext& ctx, const StencilFaceState& sf, int x, int y,
                              uint32_t key, DrawCounters& cnt) {
  DepthStencilSurface* ds = ctx.depth_stencil;
  if (ds == nullptr) return true;  // no surface: no test is enabled (validateDraw)
  uint32_t* depth_px = ds->depthRow(y) + x;
  if (ctx.depth_bounds_test &&
      (*depth_px < ctx.depth_bounds_min_key || *depth_px > ctx.depth_bounds_max_key)) {
    if constexpr (kCount) ++cnt.fragments_depth_bounds;
    return false;
  }
  const TestFate fate = depthStencilTests(ctx, sf, key, depth_px, ds->stencilRow(y) + x);
  if (fate == TestFate::Pass) return true;
  if constexpr (kCount)
    ++(fate == TestFate::DepthFail ? cnt.fragments_early_depth : cnt.fragments_early_stencil);
  return false;
}

// A row-form program with early tests: per row, every covered sample's tests
// in bit order, then the program once over the row's eight lanes, then the
// depth writes of the samples that passed. The same results as shadeSamples:
// a block's samples are distinct pixels, so no test reads another's write.
template <LaneFragmentProgram FS, bool kCount>
void shadeRows(const DrawContext& ctx, const SetupTriangle& tri, const TriangleWalk& w,
               const BlockPart& b, const float* zs, const uint32_t* keys, const FS& fs,
               StagedBlock<FS::traits.color_targets>& staged, DrawCounters& cnt, bool pretested) {
  constexpr int N = FS::traits.varyings, T = FS::traits.color_targets;
  const StencilFaceState& sf = ctx.stencil_face[w.face];
  bool wrote_depth = false;
  for (int j = 0; j < 8; ++j) {
    const unsigned row = static_cast<unsigned>(b.mask >> (8 * j)) & 0xffu;
    unsigned pass = pretested ? row : 0;
    for (unsigned m = pretested ? 0 : row; m != 0; m &= m - 1) {
      const int k = std::countr_zero(m);
      const uint32_t key = ctx.depth_test ? keys[8 * j + k] : 0;
      if (sampleSurvivesEarlyTests<kCount>(ctx, sf, b.ox + k, b.oy + j, key, cnt)) pass |= 1u << k;
    }
    if (pass == 0) continue;
    FragmentLanes<N> in = rowInput<N>(ctx, tri, b, j, pass, zs);
    if constexpr (N > 0) {
      int64_t e_row[3];
      for (int k = 0; k < 3; ++k)
        e_row[k] = b.e_origin[k] + w.step_y[k] * j;
      interpolateRowVaryings<N>(tri, ctx.varyings, e_row, w.step_x, in.varyings);
    }
    FragmentLanesOutput<T> out;
    fs(in, out);
    if constexpr (kCount) {
      cnt.fragments_shaded += std::popcount(pass);
      cnt.fragments_written += std::popcount(pass);
    }
    if (ctx.depth_write) {
      uint32_t* depth_row = ctx.depth_stencil->depthRow(b.oy + j) + b.ox;
      for (unsigned m = pass; m != 0; m &= m - 1)
        depth_row[std::countr_zero(m)] = keys[8 * j + std::countr_zero(m)];
      wrote_depth = true;
    }
    if constexpr (T > 0) staged.stageRow(j, pass, out);
  }
  if (wrote_depth) ctx.depth_stencil->summarizeBlock(b.bx, b.by);
}

// Every covered sample of the block in bit order, its outputs staged for the
// merge; the block's depth summary refreshed when one wrote depth.
template <FragmentProgram FS, bool kCount, class Trace>
void shadeSamples(const DrawContext& ctx, const SetupTriangle& tri, const TriangleWalk& w,
                  const BlockPart& b, const float* zs, const uint32_t* keys, const FS& fs,
                  StagedBlock<FS::traits.color_targets>& staged, DrawCounters& cnt, Trace& trace,
                  bool pretested) {
  constexpr int T = FS::traits.color_targets;
  bool wrote_depth = false;
  // Zeroed by shadeSample for the samples it shades only: constructing it per
  // sample zeroed dcs08's eight targets for every rejected one too (28% of
  // its wedge program's samples).
  FragmentOutput<T> out;
  for (uint64_t m = b.mask; m != 0; m &= m - 1) {
    const int bit = std::countr_zero(m);
    if (!shadeSample<FS, kCount>(ctx, tri, w, b, bit, zs, keys, fs, out, cnt, trace, pretested))
      continue;
    wrote_depth |= ctx.depth_write;
    if constexpr (T > 0) staged.stage(ctx, bit, out);
  }
  if (wrote_depth) ctx.depth_stencil->summarizeBlock(b.bx, b.by);
}

// One block of a triangle after its coverage: rejections, depth (the keys
// for the tests, the values only for a program that reads them), then the
// first shading path that applies, and the merge.
template <FragmentProgram FS, bool kCount, class Trace>
void shadeBlock(const DrawContext& ctx, const SetupTriangle& tri, const TriangleWalk& w,
                BlockPart& b, const FS& fs, DrawCounters& cnt, Trace& trace) {
  constexpr FragmentTraits kTraits = FS::traits;
  constexpr int T = kTraits.color_targets;
  if (!blockSurvivesRejection<kCount>(ctx, w, b, cnt, trace)) return;
  alignas(32) float zs[64];
  alignas(32) uint32_t keys[64];
  // Depth for the program only where it reads it (or a trace records it);
  // the tests' keys whenever there is a depth test.
  float* const z = kTraits.reads_depth || trace.active() ? zs : nullptr;
  blockDepth(ctx, tri, w, b, z, keys);
  StagedBlock<T> staged;
  if constexpr (T > 0 && kTraits.varyings == 0 && !kTraits.may_discard && !kTraits.writes_depth) {
    if (!ctx.depth_test && !ctx.stencil_test && !ctx.depth_bounds_test && !trace.active()) {
      shadeColourOnly<FS, kCount>(ctx, tri, b, z, fs, staged, cnt);
      staged.merge(ctx, b.ox, b.oy);
      return;
    }
  }
  trace.depthReady(zs);

  if constexpr (std::is_same_v<FS, NullFragment>) {
    if (!trace.active() && nullBlockPath<kCount>(ctx, w, b, keys, cnt)) return;
  }
  bool pretested = false;
  if (ctx.quiet_tests[w.face] && !trace.active()) {
    if (!blockPassesQuietTests<kCount>(ctx, w, b, keys, cnt, pretested)) return;
  }
  bool rows = false;
  if constexpr (LaneFragmentProgram<FS>) {
    rows = ctx.early_tests && !ctx.integer_targets && !trace.active();
    if (rows) shadeRows<FS, kCount>(ctx, tri, w, b, z, keys, fs, staged, cnt, pretested);
  }
  if (!rows) shadeSamples<FS, kCount>(ctx, tri, w, b, z, keys, fs, staged, cnt, trace, pretested);
  if constexpr (T > 0) {
    if (trace.pending()) {
      trace.mergeTraced(T, [&] { staged.merge(ctx, b.ox, b.oy); });
    } else {
      staged.merge(ctx, b.ox, b.oy);
    }
  }
}

}  // namespace detail

// kTrace: record the history of ctx.trace's pixel (only the tile holding it
// runs this instantiation; pixel_trace.hpp). Flattened: the steps above are
// functions for the reader, and one loop for the compiler (without it GCC
// leaves some of them out of line: fill/stencil_two_sided 11% slower).
template <FragmentProgram FS, bool kCount, bool kTrace = false>
[[gnu::flatten]] void rasterizeTile(const DrawContext& ctx, int tile, const FS& fs,
                                    DrawCounters& cnt) {
  static_assert(!kTrace || kCount, "the traced instantiation also counts");
  using Trace = std::conditional_t<kTrace, detail::BlockTrace, detail::NoTrace>;
  const TileBins& bins = *ctx.bins;
  const int ts = bins.tileSize();
  const int tile_x0 = (tile % bins.tilesX()) * ts, tile_y0 = (tile / bins.tilesX()) * ts;
  for (uint32_t index : bins.bin(tile)) {
    const SetupTriangle& tri = ctx.triangles[index];
    detail::TriangleWalk w;
    if (!detail::startWalk(ctx, tri, tile_x0, tile_y0, ts, w)) continue;
    for (int by = w.by0; by <= w.by1; ++by) {
      int64_t e_row[3];
      detail::rowEdges(tri, w, by, e_row);
      for (int bx = w.bx0; bx <= w.bx1; ++bx) {
        detail::BlockPart b;
        if (!detail::blockEdges(tri, w, e_row, bx, by, b)) continue;
        // Not counting: an invisible block need not know its coverage.
        if constexpr (!kCount) {
          if (detail::hizRejectsBlock(ctx, w, b)) continue;
        }
        if (!detail::blockCoverage(tri, w, b)) continue;
        if constexpr (kCount) {
          ++cnt.blocks_touched;
          cnt.blocks_full += b.accept;
          cnt.fragments_rasterized += std::popcount(b.mask);
        }
        Trace trace(ctx, tri, b);
        detail::shadeBlock<FS, kCount>(ctx, tri, w, b, fs, cnt, trace);
      }
    }
  }
}

}  // namespace raster
