// The tile rasterizer: one worker, one tile, its bin's triangles in
// submission order. Per triangle and 8x8 block: a 64-bit coverage mask from
// the integer edge functions (blocks trivially accepted or rejected at their
// corners), scissor, hierarchical depth and depth-bounds rejection of the
// whole block, then per sample the early or late depth/stencil tests around
// the fragment program, and the writes. Instantiated per fragment program and
// per counting mode; nothing here is virtual.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <type_traits>

#include "raster/bin.hpp"
#include "raster/counters.hpp"
#include "raster/depth_stencil_block.hpp"
#include "raster/draw_context.hpp"
#include "raster/fixed_point.hpp"
#include "raster/fragment.hpp"
#include "raster/pixel_trace.hpp"
#include "raster/simd.hpp"
#include "raster/surface.hpp"
#include "raster/texel.hpp"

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

// Pixel history: target t at (x, y) after the merge, with the channels that
// saturated, wrapped or overflowed (the unrounded blend result outside the
// format's range), given its value before and the program's outputs.
inline TracedTarget traceTarget(const TargetContext& t, int index, int x, int y,
                                const glm::vec4& before, const int64_t (&before_int)[4],
                                const glm::vec4& src, const glm::ivec4& isrc) {
  TracedTarget out;
  out.index = index;
  out.format = t.surface->format();
  out.before = before;
  out.after = t.surface->texel(x, y);
  const FormatInfo info = formatInfo(out.format);
  const BlendState& b = t.blend;
  for (int c = 0; c < info.channels; ++c) {
    if (((t.write_mask >> c) & 1) == 0) {
      out.flags[c] = '-';
      continue;
    }
    const bool alpha = c == 3;
    const BlendOp op = alpha ? b.alpha_op : b.color_op;
    const BlendFactor sfac = alpha ? b.src_alpha : b.src_color;
    const BlendFactor dfac = alpha ? b.dst_alpha : b.dst_color;
    if (info.kind == ChannelKind::Sint || info.kind == ChannelKind::Uint) {
      const int64_t ideal = b.enable ? blendInteger(op, isrc[c], sfac == BlendFactor::One,
                                                    before_int[c], dfac == BlendFactor::One)
                                     : int64_t{isrc[c]};
      const int64_t lo = info.kind == ChannelKind::Sint ? -(int64_t{1} << (info.bits - 1)) : 0;
      const int64_t hi = info.kind == ChannelKind::Sint ? (int64_t{1} << (info.bits - 1)) - 1
                                                        : (int64_t{1} << info.bits) - 1;
      if (ideal < lo || ideal > hi) {
        out.flags[c] = t.model.integer_overflow == IntegerOverflow::Wrap ? 'w' : 's';
      }
      continue;
    }
    double ideal = src[c];
    if (b.enable && op != BlendOp::Min && op != BlendOp::Max) {
      const double s = double{src[c]} * blendFactor(sfac, c, src, before, t.constant);
      const double d = double{before[c]} * blendFactor(dfac, c, src, before, t.constant);
      ideal = op == BlendOp::Add ? s + d : op == BlendOp::Subtract ? s - d : d - s;
    }
    // Saturated when the clamp moved the value by more than half a code:
    // the decoded operands are floats, so a sum that lands exactly on 1
    // (240/255 + 15/255) can come out a rounding above it.
    const double half_code = 0.5 / static_cast<double>((uint64_t{1} << info.bits) - 1);
    if (info.kind == ChannelKind::Unorm && (ideal < -half_code || ideal > 1.0 + half_code))
      out.flags[c] = 's';
    if (info.kind == ChannelKind::Half && std::fabs(ideal) > 65504.0) out.flags[c] = 'o';
    if (info.kind == ChannelKind::Float && std::isinf(static_cast<float>(ideal)) &&
        !std::isinf(src[c]) && !std::isinf(before[c])) {
      out.flags[c] = 'o';
    }
  }
  return out;
}

struct NoTrace {};

}  // namespace detail

// kTrace: record the history of ctx.trace's pixel (only the tile holding it
// runs this instantiation; pixel_trace.hpp).
template <FragmentProgram FS, bool kCount, bool kTrace = false>
void rasterizeTile(const DrawContext& ctx, int tile, const FS& fs, DrawCounters& cnt) {
  static_assert(!kTrace || kCount, "the traced instantiation also counts");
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
        alignas(32) float zs[64];  // filled below, after the whole-block rejections
        alignas(32) uint32_t keys[64];
        [[maybe_unused]] bool zs_ready = false;
        // The traced pixel's bit when this block covers it, else -1.
        [[maybe_unused]] int tbit = -1;
        std::conditional_t<kTrace, std::optional<TracedFragment>, detail::NoTrace> tf;
        [[maybe_unused]] auto traceStart = [&](int bit) {
          if constexpr (kTrace) {
            tf.emplace();
            tf->pass = ctx.trace->pass();
            tf->draw = ctx.draw_index;
            tf->primitive = tri.primitive;
            tf->front_facing = tri.front_facing;
            tf->z = zs_ready ? zs[bit] : 0.0f;
            if (ds != nullptr) {
              const int px = ox + (bit & 7), py = oy + (bit >> 3);
              tf->has_depth_stencil = true;
              tf->depth_before = tf->depth_after = ds->depthRow(py)[px];
              tf->stencil_before = tf->stencil_after = ds->stencilRow(py)[px];
            }
          }
        };
        [[maybe_unused]] auto traceFinish = [&](FragmentFate fate) {
          if constexpr (kTrace) {
            tf->fate = fate;
            if (ds != nullptr) {
              const int px = ox + (tbit & 7), py = oy + (tbit >> 3);
              tf->depth_after = ds->depthRow(py)[px];
              tf->stencil_after = ds->stencilRow(py)[px];
            }
            ctx.trace->record(std::move(*tf));
            tf.reset();
          }
        };
        if constexpr (kTrace) {
          const int tx = ctx.trace->x(), ty = ctx.trace->y();
          if ((tx >> kBlockShift) == bx && (ty >> kBlockShift) == by) {
            const int b = (ty & 7) * 8 + (tx & 7);
            if ((mask >> b) & 1) tbit = b;
          }
        }

        if (ctx.scissor) {
          const int sx0 = std::max(x0, ctx.scissor_x0), sx1 = std::min(x1, ctx.scissor_x1 - 1);
          const int sy0 = std::max(y0, ctx.scissor_y0), sy1 = std::min(y1, ctx.scissor_y1 - 1);
          const uint64_t keep = (sx0 > sx1 || sy0 > sy1)
                                    ? 0
                                    : detail::rectMask(sx0 - ox, sy0 - oy, sx1 - ox, sy1 - oy);
          if constexpr (kCount) cnt.fragments_scissor += std::popcount(mask & ~keep);
          if constexpr (kTrace) {
            if (tbit >= 0 && ((keep >> tbit) & 1) == 0) {
              traceStart(tbit);
              traceFinish(FragmentFate::Scissor);
              tbit = -1;
            }
          }
          mask &= keep;
          if (mask == 0) continue;
        }
        if constexpr (kCount) {
          // Counting: the same test as above, after the coverage it must count.
          if (hiz && detail::hizRejects(ctx.depth_func, tri_min_key, tri_max_key,
                                        ds->blockMin(bx, by), ds->blockMax(bx, by))) {
            ++cnt.blocks_hiz_rejected;
            cnt.fragments_hiz += std::popcount(mask);
            if constexpr (kTrace) {
              if (tbit >= 0) {
                traceStart(tbit);
                traceFinish(FragmentFate::HiZ);
              }
            }
            continue;
          }
        }
        if (ctx.depth_bounds_test && (ds->blockMax(bx, by) < ctx.depth_bounds_min_key ||
                                      ds->blockMin(bx, by) > ctx.depth_bounds_max_key)) {
          if constexpr (kCount) cnt.fragments_depth_bounds += std::popcount(mask);
          if constexpr (kTrace) {
            if (tbit >= 0) {
              traceStart(tbit);
              traceFinish(FragmentFate::DepthBounds);
            }
          }
          continue;
        }

        // Depth of every covered row's samples, vectorized.
        unsigned row_mask = 0;
        for (int j = 0; j < 8; ++j)
          row_mask |= (((mask >> (8 * j)) & 0xffu) != 0 ? 1u : 0u) << j;
        interpolateBlockDepth(tri, e_origin[1], e_origin[2], step_x[1], step_y[1], step_x[2],
                              step_y[2], row_mask, ctx.min_depth, ctx.max_depth, ctx.depth_format,
                              zs, ctx.depth_test ? keys : nullptr);
        zs_ready = true;

        if constexpr (std::is_same_v<FS, NullFragment>) {
          if (ctx.block_path[face] && ox + kBlockSize <= ds->width() &&
              oy + kBlockSize <= ds->height() && (!kTrace || tbit < 0)) {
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
          if (!ctx.depth_test && !ctx.stencil_test && !ctx.depth_bounds_test &&
              (!kTrace || tbit < 0)) {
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
          [[maybe_unused]] const bool traced = kTrace && bit == tbit;
          if constexpr (kTrace) {
            if (traced) traceStart(bit);
          }
          if (ctx.depth_bounds_test &&
              (*depth_px < ctx.depth_bounds_min_key || *depth_px > ctx.depth_bounds_max_key)) {
            if constexpr (kCount) ++cnt.fragments_depth_bounds;
            if constexpr (kTrace) {
              if (traced) traceFinish(FragmentFate::DepthBounds);
            }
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
            if constexpr (kTrace) {
              if (traced) {
                tf->shaded = true;
                tf->outputs = T;
                for (int t = 0; t < T; ++t) {
                  tf->color[t] = out.color[t];
                  tf->icolor[t] = out.icolor[t];
                }
              }
            }
            if constexpr (kTraits.may_discard) {
              if (out.discard) {
                if constexpr (kCount) ++cnt.fragments_discarded;
                if constexpr (kTrace) {
                  if (traced) traceFinish(FragmentFate::Discarded);
                }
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
              if constexpr (kTrace) {
                if (traced) {
                  traceFinish(fate == Fate::DepthFail ? FragmentFate::EarlyDepth
                                                      : FragmentFate::EarlyStencil);
                }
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
              if constexpr (kTrace) {
                if (traced) {
                  tf->z = in.z;
                  traceFinish(fate == Fate::DepthFail ? FragmentFate::LateDepth
                                                      : FragmentFate::LateStencil);
                }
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
          if constexpr (kTrace) {
            if (traced) {
              tf->z = in.z;
              tf->fate = FragmentFate::Written;
              if constexpr (T == 0) traceFinish(FragmentFate::Written);
            }
          }
        }
        if (wrote_depth) ds->summarizeBlock(bx, by);
        if constexpr (T > 0) {
          if constexpr (kTrace) {
            if (tbit >= 0 && tf.has_value()) {
              // The written fragment: each target before and after the merge.
              const int px = ox + (tbit & 7), py = oy + (tbit >> 3);
              glm::vec4 before[T];
              int64_t before_int[T][4] = {};
              for (int t = 0; t < T; ++t) {
                if (ctx.target[t].surface == nullptr) continue;
                before[t] = ctx.target[t].surface->texel(px, py);
                const ColorFormat f = ctx.target[t].surface->format();
                if (isIntegerFormat(f)) {
                  const uint8_t* p =
                      ctx.target[t].surface->row(py) + px * formatInfo(f).bytes_per_pixel;
                  for (int c = 0; c < formatInfo(f).channels; ++c)
                    before_int[t][c] = decodeInteger(f, p, c);
                }
              }
              merge();
              for (int t = 0; t < T; ++t) {
                if (ctx.target[t].surface == nullptr) continue;
                tf->targets.push_back(detail::traceTarget(ctx.target[t], t, px, py, before[t],
                                                          before_int[t], tf->color[t],
                                                          tf->icolor[t]));
              }
              traceFinish(FragmentFate::Written);
              continue;
            }
          }
          merge();
        }
      }
    }
  }
}

}  // namespace raster
