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

#include "raster/bin.hpp"
#include "raster/counters.hpp"
#include "raster/draw_context.hpp"
#include "raster/fixed_point.hpp"
#include "raster/fragment.hpp"

namespace raster {
namespace detail {

// Bits of the pixels [x0, x1] x [y0, y1] (block-relative, inclusive).
inline uint64_t rectMask(int x0, int y0, int x1, int y1) {
  const uint64_t row = ((uint64_t{1} << (x1 - x0 + 1)) - 1) << x0;
  uint64_t m = 0;
  for (int y = y0; y <= y1; ++y) m |= row << (8 * y);
  return m;
}

inline bool hizRejects(CompareFunc f, uint32_t tri_min, uint32_t tri_max, uint32_t blk_min,
                       uint32_t blk_max) {
  switch (f) {
    case CompareFunc::Never: return true;
    case CompareFunc::Less: return tri_min >= blk_max;
    case CompareFunc::LessEqual: return tri_min > blk_max;
    case CompareFunc::Greater: return tri_max <= blk_min;
    case CompareFunc::GreaterEqual: return tri_max < blk_min;
    case CompareFunc::Equal: return tri_max < blk_min || tri_min > blk_max;
    default: return false;
  }
}

template <int T>
inline void writeColors(const DrawContext& ctx, const FragmentOutput<T>& out, int x, int y) {
  for (int t = 0; t < T; ++t) {
    ColorSurface* s = ctx.color[t];
    const uint8_t mask = ctx.color_mask[t];
    if (s == nullptr || mask == 0) continue;
    uint8_t* p = s->row(y) + 4 * x;
    for (int c = 0; c < 4; ++c) {
      if (mask & (1u << c)) p[c] = unorm8FromFloat(out.color[t][c]);
    }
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
      tri_min_key = depthKey(ctx.depth_format, clampDepth(tri.zmin + tri.bias, ctx.min_depth, ctx.max_depth));
      tri_max_key = depthKey(ctx.depth_format, clampDepth(tri.zmax + tri.bias, ctx.min_depth, ctx.max_depth));
    }
    const int64_t step_x[3] = {tri.edge[0].a * kSubPixelOne, tri.edge[1].a * kSubPixelOne,
                               tri.edge[2].a * kSubPixelOne};
    const int64_t step_y[3] = {tri.edge[0].b * kSubPixelOne, tri.edge[1].b * kSubPixelOne,
                               tri.edge[2].b * kSubPixelOne};

    for (int by = ry0 >> kBlockShift; by <= (ry1 >> kBlockShift); ++by) {
      for (int bx = rx0 >> kBlockShift; bx <= (rx1 >> kBlockShift); ++bx) {
        const int ox = bx << kBlockShift, oy = by << kBlockShift;
        const int x0 = std::max(rx0, ox), x1 = std::min(rx1, ox + kBlockSize - 1);
        const int y0 = std::max(ry0, oy), y1 = std::min(ry1, oy + kBlockSize - 1);

        // Coverage of the block's part of the bounding box.
        bool reject = false, accept = true;
        for (const EdgeFunction& e : tri.edge) {
          reject |= edgeMaxOverRect(e, x0, y0, x1, y1) < 0;
          accept &= edgeMinOverRect(e, x0, y0, x1, y1) >= 0;
        }
        if (reject) continue;
        // Unbiased edge values at the block origin's sample.
        int64_t e_origin[3];
        for (int k = 0; k < 3; ++k) {
          const EdgeFunction& e = tri.edge[k];
          e_origin[k] = e.a * pixelCenterFixed(ox) + e.b * pixelCenterFixed(oy) + e.c;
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
              for (int k = 0; k < 3; ++k) e[k] += step_x[k];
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
          const uint64_t keep =
              (sx0 > sx1 || sy0 > sy1) ? 0 : detail::rectMask(sx0 - ox, sy0 - oy, sx1 - ox, sy1 - oy);
          if constexpr (kCount) cnt.fragments_scissor += std::popcount(mask & ~keep);
          mask &= keep;
          if (mask == 0) continue;
        }
        if (hiz && detail::hizRejects(ctx.depth_func, tri_min_key, tri_max_key,
                                      ds->blockMin(bx, by), ds->blockMax(bx, by))) {
          if constexpr (kCount) {
            ++cnt.blocks_hiz_rejected;
            cnt.fragments_hiz += std::popcount(mask);
          }
          continue;
        }
        if (ctx.depth_bounds_test && (ds->blockMax(bx, by) < ctx.depth_bounds_min_key ||
                                      ds->blockMin(bx, by) > ctx.depth_bounds_max_key)) {
          if constexpr (kCount) cnt.fragments_depth_bounds += std::popcount(mask);
          continue;
        }

        bool wrote_depth = false;
        while (mask != 0) {
          const int bit = std::countr_zero(mask);
          mask &= mask - 1;
          const int i = bit & 7, j = bit >> 3;
          const int x = ox + i, y = oy + j;
          int64_t e[3];
          for (int k = 0; k < 3; ++k) e[k] = e_origin[k] + step_x[k] * i + step_y[k] * j;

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
          in.x = x;
          in.y = y;
          in.front_facing = tri.front_facing;
          in.z = interpolateDepth(tri, e[1], e[2], ctx.min_depth, ctx.max_depth);
          uint32_t key = 0;
          if (ctx.depth_test) key = depthKey(ctx.depth_format, in.z);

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
                ++(fate == Fate::DepthFail ? cnt.fragments_early_depth : cnt.fragments_early_stencil);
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
          if constexpr (T > 0) detail::writeColors<T>(ctx, out, x, y);
          if constexpr (kCount) ++cnt.fragments_written;
        }
        if (wrote_depth) ds->summarizeBlock(bx, by);
      }
    }
  }
}

}  // namespace raster
