// Coverage of one triangle over the 8x8 blocks of a tile, from its integer
// edge functions: the walk's per-triangle constants, each block's edge values
// at its origin with trivial rejection and acceptance at the corners of the
// block's part of the bounding box, the 64-bit coverage mask, and the
// whole-block hierarchical-depth test. Integer arithmetic only; the tile
// rasterizer (rasterize_tile.hpp) walks the blocks and shades what is left.
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/depth_stencil.hpp"
#include "raster/draw_context.hpp"
#include "raster/fixed_point.hpp"
#include "raster/limits.hpp"
#include "raster/setup_triangle.hpp"
#include "raster/simd.hpp"
#include "raster/surface.hpp"

namespace raster::detail {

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

// Per-triangle constants of the block walk over one tile.
struct TriangleWalk {
  int rx0, rx1, ry0, ry1;  // the triangle's bounding box inside the tile (inclusive)
  int bx0, bx1, by0, by1;  // the blocks it spans
  int face;                // 1 front, 0 back: the stencil face
  bool hiz;                // whole-block depth rejection applies
  uint32_t tri_min_key, tri_max_key;
  int64_t step_x[3], step_y[3];                      // edge increments per pixel
  int64_t block_step_x[3];                           // ... per block
  int64_t block_max_offset[3], block_min_offset[3];  // extremes over a whole block
};

// The walk's constants; false when the triangle's box misses the tile.
inline bool startWalk(const DrawContext& ctx, const SetupTriangle& tri, int tile_x0, int tile_y0,
                      int tile_size, TriangleWalk& w) {
  w.rx0 = std::max(tri.min_x, tile_x0), w.rx1 = std::min(tri.max_x, tile_x0 + tile_size - 1);
  w.ry0 = std::max(tri.min_y, tile_y0), w.ry1 = std::min(tri.max_y, tile_y0 + tile_size - 1);
  if (w.rx0 > w.rx1 || w.ry0 > w.ry1) return false;
  w.bx0 = w.rx0 >> kBlockShift, w.bx1 = w.rx1 >> kBlockShift;
  w.by0 = w.ry0 >> kBlockShift, w.by1 = w.ry1 >> kBlockShift;
  w.face = tri.front_facing ? 1 : 0;
  w.hiz = ctx.hiz_reject[w.face];
  w.tri_min_key = w.tri_max_key = 0;
  if (w.hiz) {
    w.tri_min_key =
        depthKey(ctx.depth_format, clampDepth(tri.zmin + tri.bias, ctx.min_depth, ctx.max_depth));
    w.tri_max_key =
        depthKey(ctx.depth_format, clampDepth(tri.zmax + tri.bias, ctx.min_depth, ctx.max_depth));
  }
  for (int k = 0; k < 3; ++k) {
    w.step_x[k] = tri.edge[k].a * kSubPixelOne;
    w.step_y[k] = tri.edge[k].b * kSubPixelOne;
    w.block_step_x[k] = w.step_x[k] * kBlockSize;
    const int64_t ax = w.step_x[k] * (kBlockSize - 1), ay = w.step_y[k] * (kBlockSize - 1);
    w.block_max_offset[k] = std::max<int64_t>(ax, 0) + std::max<int64_t>(ay, 0);
    w.block_min_offset[k] = std::min<int64_t>(ax, 0) + std::min<int64_t>(ay, 0);
  }
  return true;
}

// The unbiased edge values at the origin sample of block row by's first block.
inline void rowEdges(const SetupTriangle& tri, const TriangleWalk& w, int by, int64_t (&e_row)[3]) {
  for (int k = 0; k < 3; ++k) {
    const EdgeFunction& e = tri.edge[k];
    e_row[k] = e.a * pixelCenterFixed(w.bx0 << kBlockShift) +
               e.b * pixelCenterFixed(by << kBlockShift) + e.c;
  }
}

// One block's part of a triangle.
struct BlockPart {
  int bx, by, ox, oy;   // the block and its origin pixel
  int x0, x1, y0, y1;   // the triangle's box inside the block (pixels, inclusive)
  int64_t e_origin[3];  // unbiased edge values at the block origin's sample
  bool accept;          // every sample of the box is covered
  uint64_t mask;        // covered samples, bit 8 j + i (blockCoverage)
};

// Edge values at the block's origin (stepped from the row's first block) and
// the trivial tests: the extremes of each edge over the block's part of the
// bounding box lie at its corners. False when no sample can be covered.
inline bool blockEdges(const SetupTriangle& tri, const TriangleWalk& w, const int64_t (&e_row)[3],
                       int bx, int by, BlockPart& b) {
  b.bx = bx, b.by = by;
  b.ox = bx << kBlockShift, b.oy = by << kBlockShift;
  b.x0 = std::max(w.rx0, b.ox), b.x1 = std::min(w.rx1, b.ox + kBlockSize - 1);
  b.y0 = std::max(w.ry0, b.oy), b.y1 = std::min(w.ry1, b.oy + kBlockSize - 1);
  bool reject = false, accept = true;
  const bool whole = b.x1 - b.x0 == kBlockSize - 1 && b.y1 - b.y0 == kBlockSize - 1;
  const int i0 = b.x0 - b.ox, i1 = b.x1 - b.ox, j0 = b.y0 - b.oy, j1 = b.y1 - b.oy;
  for (int k = 0; k < 3; ++k) {
    b.e_origin[k] = e_row[k] + w.block_step_x[k] * (bx - w.bx0);
    const int64_t base = b.e_origin[k] + tri.edge[k].bias;
    if (whole) {
      reject |= base + w.block_max_offset[k] < 0;
      accept &= base + w.block_min_offset[k] >= 0;
    } else {
      const int64_t ax0 = w.step_x[k] * i0, ax1 = w.step_x[k] * i1;
      const int64_t by0 = w.step_y[k] * j0, by1 = w.step_y[k] * j1;
      reject |= base + std::max(ax0, ax1) + std::max(by0, by1) < 0;
      accept &= base + std::min(ax0, ax1) + std::min(by0, by1) >= 0;
    }
  }
  b.accept = accept;
  return !reject;
}

// The coverage mask: the whole box when accepted, else every sample's biased
// edge values (the top-left rule lives in the bias), a row of 8 at a time in
// two vectors of four int64 lanes: sample (i, j) holds
// e_origin + bias + step_y j + step_x i, the same integers a per-sample loop
// steps to, and is covered when no edge is negative (the sign bit of their OR).
// Columns outside the box are masked off. False when the mask is empty.
inline bool blockCoverage(const SetupTriangle& tri, const TriangleWalk& w, BlockPart& b) {
  const int i0 = b.x0 - b.ox, i1 = b.x1 - b.ox, j0 = b.y0 - b.oy, j1 = b.y1 - b.oy;
  if (b.accept) {
    b.mask = rectMask(i0, j0, i1, j1);
    return true;
  }
  simd::l4 lo[3], hi[3], down[3];
  for (int k = 0; k < 3; ++k) {
    const int64_t sx = w.step_x[k];
    const int64_t e = b.e_origin[k] + tri.edge[k].bias + w.step_y[k] * j0;
    lo[k] = simd::l4{e, e + sx, e + 2 * sx, e + 3 * sx};
    hi[k] = lo[k] + simd::splat<simd::l4>(4 * sx);
    down[k] = simd::splat<simd::l4>(w.step_y[k]);
  }
  const uint64_t columns = ((uint64_t{1} << (i1 - i0 + 1)) - 1) << i0;
  uint64_t mask = 0;
  for (int j = j0; j <= j1; ++j) {
    const unsigned outside =
        simd::signBits(lo[0] | lo[1] | lo[2]) | simd::signBits(hi[0] | hi[1] | hi[2]) << 4;
    mask |= (~uint64_t{outside} & columns) << (8 * j);
    for (int k = 0; k < 3; ++k) {
      lo[k] += down[k];
      hi[k] += down[k];
    }
  }
  b.mask = mask;
  return mask != 0;
}

// Whether hierarchical depth rejects the whole block: the triangle's depth
// range against the block's stored range (DepthStencilSurface's summaries).
inline bool hizRejectsBlock(const DrawContext& ctx, const TriangleWalk& w, const BlockPart& b) {
  return w.hiz && hizRejects(ctx.depth_func, w.tri_min_key, w.tri_max_key,
                             ctx.depth_stencil->blockMin(b.bx, b.by),
                             ctx.depth_stencil->blockMax(b.bx, b.by));
}

}  // namespace raster::detail
