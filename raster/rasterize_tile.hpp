// The tile rasterizer: one worker, one tile, its bin's triangles in
// submission order. Per triangle and 8x8 block: a 64-bit coverage mask from
// the integer edge functions (blocks trivially accepted or rejected at their
// corners), scissor, hierarchical depth and depth-bounds rejection of the
// whole block, then per sample the early or late depth/stencil tests around
// the fragment program, and the writes. Instantiated per fragment program and
// per counting mode; nothing here is virtual.
#pragma once

#include <bit>
#include <cstdint>
#include <type_traits>

#include "raster/bin.hpp"
#include "raster/counters.hpp"
#include "raster/depth_stencil_block.hpp"
#include "raster/draw_context.hpp"
#include "raster/fixed_point.hpp"
#include "raster/fragment.hpp"
#include "raster/simd.hpp"

namespace raster {
namespace detail {

// Bits of the pixels [x0, x1] x [y0, y1] (block-relative, inclusive).
inline uint64_t rectMask(int x0, int y0, int x1, int y1) {
  const uint64_t row = ((uint64_t{1} << (x1 - x0 + 1)) - 1) << x0;
  uint64_t m = 0;
  for (int y = y0; y <= y1; ++y)
    m |= row << (8 * y);
  return m;
}

inline bool hizRejects(CompareFunc f, uint32_t tri_min, uint32_t tri_max, uint32_t blk_min,
                       uint32_t blk_max) {
  switch (f) {
    case CompareFunc::Never:
      return true;
    case CompareFunc::Less:
      return tri_min >= blk_max;
    case CompareFunc::LessEqual:
      return tri_min > blk_max;
    case CompareFunc::Greater:
      return tri_max <= blk_min;
    case CompareFunc::GreaterEqual:
      return tri_max < blk_min;
    case CompareFunc::Equal:
      return tri_max < blk_min || tri_min > blk_max;
    default:
      return false;
  }
}

}  // namespace detail

template <FragmentProgram FS, bool kCount>
void rasterizeTile(const DrawContext& ctx, int tile, const FS& fs, DrawCounters& cnt) {
  constexpr FragmentTraits kTraits = FS::traits;
  constexpr int N = kTraits.varyings;
  constexpr int T = kTraits.color_targets;

  const TileBins& bins = *ctx.bins;
  const int ts = bins.tileSize();
  const int tile_x0 = (tile % bins.tilesX()) * ts, tile_y0 = (tile / bins.tilesX()) * ts;
  DepthStencilSurface* ds = ctx.depth_stencil;

  for (uint32_t index : bins.bin(tile)) {
    const SetupTriangle& tri = ctx.triangles[index];
    const int rx0 = std::max(tri.min_x, tile_x0), rx1 = std::min(tri.max_x, tile_x0 + ts - 1);
    const int ry0 = std::max(tri.min_y, tile_y0), ry1 = std::min(tri.max_y, tile_y0 + ts - 1);
    if (rx0 > rx1 || ry0 > ry1) continue;

    const int face = tri.front_facing ? 1 : 0;
    const StencilFaceState& sf = ctx.stencil_face[face];
    const bool hiz = ctx.hiz_reject[face];
    uint32_t tri_min_key = 0, tri_max_key = 0;
    if (hiz) {
      tri_min_key =
          depthKey(ctx.depth_format, clampDepth(tri.zmin + tri.bias, ctx.min_depth, ctx.max_depth));
      tri_max_key =
          depthKey(ctx.depth_format, clampDepth(tri.zmax + tri.bias, ctx.min_depth, ctx.max_depth));
    }
    const int64_t step_x[3] = {tri.edge[0].a * kSubPixelOne, tri.edge[1].a * kSubPixelOne,
                               tri.edge[2].a * kSubPixelOne};
    const int64_t step_y[3] = {tri.edge[0].b * kSubPixelOne, tri.edge[1].b * kSubPixelOne,
                               tri.edge[2].b * kSubPixelOne};

    // Per-triangle constants of the block walk.
    const int bx0 = rx0 >> kBlockShift, bx1 = rx1 >> kBlockShift;
    int64_t block_step_x[3], block_max_offset[3], block_min_offset[3];
    for (int k = 0; k < 3; ++k) {
      block_step_x[k] = step_x[k] * kBlockSize;
      const int64_t ax = step_x[k] * (kBlockSize - 1), ay = step_y[k] * (kBlockSize - 1);
      block_max_offset[k] = std::max<int64_t>(ax, 0) + std::max<int64_t>(ay, 0);
      block_min_offset[k] = std::min<int64_t>(ax, 0) + std::min<int64_t>(ay, 0);
    }

    for (int by = ry0 >> kBlockShift; by <= (ry1 >> kBlockShift); ++by) {
      int64_t e_row[3];
      for (int k = 0; k < 3; ++k) {
        const EdgeFunction& e = tri.edge[k];
        e_row[k] = e.a * pixelCenterFixed(bx0 << kBlockShift) +
                   e.b * pixelCenterFixed(by << kBlockShift) + e.c;
      }
      for (int bx = bx0; bx <= bx1; ++bx) {
        const int ox = bx << kBlockShift, oy = by << kBlockShift;
        const int x0 = std::max(rx0, ox), x1 = std::min(rx1, ox + kBlockSize - 1);
        const int y0 = std::max(ry0, oy), y1 = std::min(ry1, oy + kBlockSize - 1);

        // Unbiased edge values at the block origin's sample (stepped from the
        // row's first block); the extremes of each edge over the block's part
        // of the bounding box lie at its corners.
        int64_t e_origin[3];
        bool reject = false, accept = true;
        const bool whole = x1 - x0 == kBlockSize - 1 && y1 - y0 == kBlockSize - 1;
        const int i0 = x0 - ox, i1 = x1 - ox, j0 = y0 - oy, j1 = y1 - oy;
        for (int k = 0; k < 3; ++k) {
          e_origin[k] = e_row[k] + block_step_x[k] * (bx - bx0);
          const int64_t base = e_origin[k] + tri.edge[k].bias;
          if (whole) {
            reject |= base + block_max_offset[k] < 0;
            accept &= base + block_min_offset[k] >= 0;
          } else {
            const int64_t ax0 = step_x[k] * i0, ax1 = step_x[k] * i1;
            const int64_t by0 = step_y[k] * j0, by1 = step_y[k] * j1;
            reject |= base + std::max(ax0, ax1) + std::max(by0, by1) < 0;
            accept &= base + std::min(ax0, ax1) + std::min(by0, by1) >= 0;
          }
        }
        if (reject) continue;
        if constexpr (!kCount) {
          // Not counting: an invisible block need not know its coverage.
          if (hiz && detail::hizRejects(ctx.depth_func, tri_min_key, tri_max_key,
                                        ds->blockMin(bx, by), ds->blockMax(bx, by))) {
            continue;
          }
        }
        uint64_t mask;
        if (accept) {
          mask = detail::rectMask(x0 - ox, y0 - oy, x1 - ox, y1 - oy);
        } else {
          mask = 0;
          for (int y = y0; y <= y1; ++y) {
            const int j = y - oy;
            int64_t e[3];
            for (int k = 0; k < 3; ++k) {
              e[k] = e_origin[k] + tri.edge[k].bias + step_y[k] * j + step_x[k] * (x0 - ox);
            }
            for (int x = x0; x <= x1; ++x) {
              if ((e[0] | e[1] | e[2]) >= 0) mask |= uint64_t{1} << (j * 8 + (x - ox));
              for (int k = 0; k < 3; ++k)
                e[k] += step_x[k];
            }
          }
          if (mask == 0) continue;
        }
        if constexpr (kCount) {
          ++cnt.blocks_touched;
          cnt.blocks_full += accept;
          cnt.fragments_rasterized += std::popcount(mask);
        }

        if (ctx.scissor) {
          const int sx0 = std::max(x0, ctx.scissor_x0), sx1 = std::min(x1, ctx.scissor_x1 - 1);
          const int sy0 = std::max(y0, ctx.scissor_y0), sy1 = std::min(y1, ctx.scissor_y1 - 1);
          const uint64_t keep = (sx0 > sx1 || sy0 > sy1)
                                    ? 0
                                    : detail::rectMask(sx0 - ox, sy0 - oy, sx1 - ox, sy1 - oy);
          if constexpr (kCount) cnt.fragments_scissor += std::popcount(mask & ~keep);
          mask &= keep;
          if (mask == 0) continue;
        }
        if constexpr (kCount) {
          // Counting: the same test as above, after the coverage it must count.
          if (hiz && detail::hizRejects(ctx.depth_func, tri_min_key, tri_max_key,
                                        ds->blockMin(bx, by), ds->blockMax(bx, by))) {
            ++cnt.blocks_hiz_rejected;
            cnt.fragments_hiz += std::popcount(mask);
            continue;
          }
        }
        if (ctx.depth_bounds_test && (ds->blockMax(bx, by) < ctx.depth_bounds_min_key ||
                                      ds->blockMin(bx, by) > ctx.depth_bounds_max_key)) {
          if constexpr (kCount) cnt.fragments_depth_bounds += std::popcount(mask);
          continue;
        }

        // Depth of every covered row's samples, vectorized.
        alignas(32) float zs[64];
        alignas(32) uint32_t keys[64];
        unsigned row_mask = 0;
        for (int j = 0; j < 8; ++j)
          row_mask |= (((mask >> (8 * j)) & 0xffu) != 0 ? 1u : 0u) << j;
        interpolateBlockDepth(tri, e_origin[1], e_origin[2], step_x[1], step_y[1], step_x[2],
                              step_y[2], row_mask, ctx.min_depth, ctx.max_depth, ctx.depth_format,
                              zs, ctx.depth_test ? keys : nullptr);

        if constexpr (std::is_same_v<FS, NullFragment>) {
          if (ctx.block_path[face] && ox + kBlockSize <= ds->width() &&
              oy + kBlockSize <= ds->height()) {
            const uint64_t passed = detail::depthStencilBlock(ctx, face, *ds, ox, oy, mask, keys);
            if constexpr (kCount) {
              const int n_passed = std::popcount(passed);
              cnt.fragments_early_depth += std::popcount(mask) - n_passed;
              cnt.fragments_shaded += n_passed;
              cnt.fragments_written += n_passed;
            }
            continue;
          }
        }

        // Outputs staged per block, then merged into each target once (blend_target.hpp).
        [[maybe_unused]] glm::vec4 staged[T > 0 ? T : 1][64];
        [[maybe_unused]] glm::ivec4 staged_int[T > 0 ? T : 1][64];
        [[maybe_unused]] uint64_t staged_mask = 0;
        [[maybe_unused]] auto stage = [&](int bit, const FragmentOutput<T>& out) {
          for (int t = 0; t < T; ++t) {
            staged[t][bit] = out.color[t];
            if (ctx.integer_targets) staged_int[t][bit] = out.icolor[t];
          }
          staged_mask |= uint64_t{1} << bit;
        };
        [[maybe_unused]] auto merge = [&] {
          for (int t = 0; t < T; ++t) {
            writeTargetBlock(ctx.target[t], ox, oy, staged_mask, staged[t], staged_int[t]);
          }
        };

        // Colour-only draws (no depth, stencil or bounds test): shade and stage.
        if constexpr (T > 0 && N == 0 && !kTraits.may_discard && !kTraits.writes_depth) {
          if (!ctx.depth_test && !ctx.stencil_test && !ctx.depth_bounds_test) {
            for (uint64_t m = mask; m != 0; m &= m - 1) {
              const int bit = std::countr_zero(m);
              FragmentInput<0> in;
              in.model = ctx.model;
              in.x = ox + (bit & 7);
              in.y = oy + (bit >> 3);
              in.z = zs[bit];
              in.front_facing = tri.front_facing;
              FragmentOutput<T> out;
              fs(in, out);
              stage(bit, out);
            }
            if constexpr (kCount) {
              cnt.fragments_shaded += std::popcount(mask);
              cnt.fragments_written += std::popcount(mask);
            }
            merge();
            continue;
          }
        }

        bool wrote_depth = false;
        while (mask != 0) {
          const int bit = std::countr_zero(mask);
          mask &= mask - 1;
          const int i = bit & 7, j = bit >> 3;
          const int x = ox + i, y = oy + j;
          [[maybe_unused]] int64_t e[3];  // unbiased edge values: only varyings need them
          if constexpr (N > 0) {
            for (int k = 0; k < 3; ++k)
              e[k] = e_origin[k] + step_x[k] * i + step_y[k] * j;
          }

          uint32_t* depth_px = nullptr;
          uint8_t* stencil_px = nullptr;
          if (ds != nullptr) {
            depth_px = ds->depthRow(y) + x;
            stencil_px = ds->stencilRow(y) + x;
          }
          if (ctx.depth_bounds_test &&
              (*depth_px < ctx.depth_bounds_min_key || *depth_px > ctx.depth_bounds_max_key)) {
            if constexpr (kCount) ++cnt.fragments_depth_bounds;
            continue;
          }

          FragmentInput<N> in;
          in.model = ctx.model;
          in.x = x;
          in.y = y;
          in.front_facing = tri.front_facing;
          in.z = zs[bit];
          uint32_t key = ctx.depth_test ? keys[bit] : 0;

          // Stencil then depth, with their side effects on the stencil buffer.
          enum class Fate { Pass, StencilFail, DepthFail };
          auto depthStencil = [&]() -> Fate {
            if (ctx.stencil_test) {
              const uint8_t s = *stencil_px;
              if (!stencilTest(sf, s)) {
                *stencil_px = applyStencilOp(sf.fail, s, sf.ref, sf.write_mask);
                return Fate::StencilFail;
              }
            }
            if (ctx.depth_test && !compare(ctx.depth_func, key, *depth_px)) {
              if (ctx.stencil_test) {
                *stencil_px = applyStencilOp(sf.depth_fail, *stencil_px, sf.ref, sf.write_mask);
              }
              return Fate::DepthFail;
            }
            if (ctx.stencil_test) {
              *stencil_px = applyStencilOp(sf.pass, *stencil_px, sf.ref, sf.write_mask);
            }
            return Fate::Pass;
          };
          auto shade = [&](FragmentOutput<T>& out) -> bool {
            if constexpr (N > 0) {
              interpolateVaryings<N>(tri, ctx.varyings, e[0], e[1], e[2], in.varyings);
            }
            fs(in, out);
            if constexpr (kCount) ++cnt.fragments_shaded;
            if constexpr (kTraits.may_discard) {
              if (out.discard) {
                if constexpr (kCount) ++cnt.fragments_discarded;
                return false;
              }
            }
            return true;
          };

          FragmentOutput<T> out;
          if (ctx.early_tests) {
            const Fate fate = depthStencil();
            if (fate != Fate::Pass) {
              if constexpr (kCount) {
                ++(fate == Fate::DepthFail ? cnt.fragments_early_depth
                                           : cnt.fragments_early_stencil);
              }
              continue;
            }
            if (!shade(out)) continue;
          } else {
            if (!shade(out)) continue;
            if constexpr (kTraits.writes_depth) {
              in.z = clampDepth(out.depth, ctx.min_depth, ctx.max_depth);
              if (ctx.depth_test) key = depthKey(ctx.depth_format, in.z);
            }
            const Fate fate = depthStencil();
            if (fate != Fate::Pass) {
              if constexpr (kCount) {
                ++(fate == Fate::DepthFail ? cnt.fragments_late_depth : cnt.fragments_late_stencil);
              }
              continue;
            }
          }
          if (ctx.depth_write) {
            *depth_px = key;
            wrote_depth = true;
          }
          if constexpr (T > 0) stage(bit, out);
          if constexpr (kCount) ++cnt.fragments_written;
        }
        if (wrote_depth) ds->summarizeBlock(bx, by);
        if constexpr (T > 0) merge();
      }
    }
  }
}

}  // namespace raster
