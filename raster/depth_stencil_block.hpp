// The vectorized depth/stencil stage of NullFragment draws: depth test,
// depth write and the stencil ops of a whole 8x8 block, four samples at a
// time, with the block's hierarchical-depth summary kept exact. The
// per-sample path of rasterize_tile.hpp is its scalar reference; every
// stencil and depth test runs both (docs/precision.md, "Stencil").
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/draw_context.hpp"
#include "raster/simd.hpp"
#include "raster/surface.hpp"

namespace raster::detail {

// Depth test and stencil update of the covered samples of one full 8x8 block
// for a NullFragment draw (DrawContext::block_path): the same tests and ops as
// the per-sample path, four samples at a time. Returns the mask of samples
// that passed.
inline uint64_t depthStencilBlock(const DrawContext& ctx, int face, DepthStencilSurface& ds, int ox,
                                  int oy, uint64_t mask, const uint32_t* keys) {
  using namespace simd;
  const DrawContext::AffineStencilOp p_op = ctx.stencil_pass_op[face];
  const DrawContext::AffineStencilOp f_op = ctx.stencil_zfail_op[face];
  const u4 pa = splat<u4>(p_op.a), px = splat<u4>(p_op.x), pd = splat<u4>(p_op.d);
  const u4 fa = splat<u4>(f_op.a), fx = splat<u4>(f_op.x), fd = splat<u4>(f_op.d);
  const u4 wm = splat<u4>(ctx.stencil_face[face].write_mask);
  const CompareFunc func = ctx.depth_test ? ctx.depth_func : CompareFunc::Always;
  auto depthPass = [func](u4 k, u4 d) -> i4 {
    switch (func) {
      case CompareFunc::Never:
        return i4{};
      case CompareFunc::Less:
        return k < d;
      case CompareFunc::Equal:
        return k == d;
      case CompareFunc::LessEqual:
        return k <= d;
      case CompareFunc::Greater:
        return k > d;
      case CompareFunc::NotEqual:
        return k != d;
      case CompareFunc::GreaterEqual:
        return k >= d;
      case CompareFunc::Always:
        break;
    }
    return splat<i4>(-1);
  };
  uint64_t passed = 0;
  u4 lo = splat<u4>(UINT32_MAX), hi = splat<u4>(0);  // block summary, when depth is written
  for (int j = 0; j < 8; ++j) {
    uint32_t* drow = ds.depthRow(oy + j) + ox;
    uint8_t* srow = ds.stencilRow(oy + j) + ox;
    const unsigned m = static_cast<unsigned>(mask >> (8 * j)) & 0xffu;
    for (int h = 0; h < 2; ++h) {
      const u4 d = load<u4>(drow + 4 * h);
      const unsigned mh = (m >> (4 * h)) & 0xfu;
      if (mh == 0) {
        lo = minOf(lo, d), hi = maxOf(hi, d);
        continue;
      }
      const i4 cov = laneMask(mh);
      const u4 k = load<u4>(keys + 8 * j + 4 * h);
      const i4 pass = depthPass(k, d) & cov;
      if (ctx.depth_write) {
        const u4 nd = select(pass, k, d);
        store(drow + 4 * h, nd);
        lo = minOf(lo, nd), hi = maxOf(hi, nd);
      }
      if (ctx.stencil_test) {
        const u4 st = __builtin_convertvector(load<b4>(srow + 4 * h), u4);
        const u4 via_pass = (((st & pa) ^ px) + pd) & 0xffu;
        const u4 via_fail = (((st & fa) ^ fx) + fd) & 0xffu;
        const u4 next = (st & ~wm) | (select(pass, via_pass, via_fail) & wm);
        store(srow + 4 * h, __builtin_convertvector(select(cov, next, st), b4));
      }
      passed |= uint64_t{bitsOf(pass)} << (8 * j + 4 * h);
    }
  }
  if (ctx.depth_write) {
    const uint32_t l = std::min(std::min(lo[0], lo[1]), std::min(lo[2], lo[3]));
    const uint32_t u = std::max(std::max(hi[0], hi[1]), std::max(hi[2], hi[3]));
    ds.setBlockSummary(ox >> kBlockShift, oy >> kBlockShift, l, u);
  }
  return passed;
}

}  // namespace raster::detail
