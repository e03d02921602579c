// The vectorized depth/stencil stage of a whole 8x8 block, a row of eight
// samples at a time: for NullFragment draws the depth test, depth write and stencil ops,
// with the block's hierarchical-depth summary kept exact; for any draw whose
// tests change nothing, the early tests alone. The per-sample path of
// rasterize_tile.hpp is their scalar reference; the stencil and depth tests
// run both (docs/precision.md, "Stencil" and "Early and late tests").
#pragma once

#include <algorithm>
#include <cstdint>

#include "raster/depth_stencil.hpp"
#include "raster/draw_context.hpp"
#include "raster/simd.hpp"
#include "raster/surface.hpp"

namespace raster::detail {

// The early stencil and depth tests of the covered samples of one full 8x8
// block, for a face whose tests change nothing (DrawContext::quiet_tests):
// the samples that pass both, and those that fail the stencil test and, of
// the rest, the depth test, as the per-sample tests decide them one by one.
struct EarlyTestMasks {
  uint64_t passed = 0, stencil_failed = 0, depth_failed = 0;
};
inline EarlyTestMasks earlyTestsBlock(const DrawContext& ctx, int face,
                                      const DepthStencilSurface& ds, int ox, int oy, uint64_t mask,
                                      const uint32_t* keys) {
  using namespace simd;
  const StencilFaceState& sf = ctx.stencil_face[face];
  const u8 rmask = splat<u8>(sf.read_mask);
  const u8 ref = splat<u8>(uint32_t{sf.ref} & sf.read_mask);
  const CompareFunc sfunc = ctx.stencil_test ? sf.func : CompareFunc::Always;
  const CompareFunc dfunc = ctx.depth_func;
  EarlyTestMasks r;
  for (int j = 0; j < 8; ++j) {
    const uint64_t m = (mask >> (8 * j)) & 0xffu;
    if (m == 0) continue;
    const u8 st = __builtin_convertvector(load<b8>(ds.stencilRow(oy + j) + ox), u8);
    const i8 s_pass = compareAs(sfunc, ref, st & rmask);
    // Without a depth test the keys were never computed.
    const i8 d_pass = ctx.depth_test ? compareAs(dfunc, load<u8>(keys + 8 * j),
                                                 load<u8>(ds.depthRow(oy + j) + ox))
                                     : splat<i8>(-1);
    const uint64_t s_bits = bitsOf(s_pass), d_bits = bitsOf(d_pass);
    r.stencil_failed |= (m & ~s_bits) << (8 * j);
    r.depth_failed |= (m & s_bits & ~d_bits) << (8 * j);
    r.passed |= (m & s_bits & d_bits) << (8 * j);
  }
  return r;
}

// Depth test and stencil update of the covered samples of one full 8x8 block
// for a NullFragment draw (DrawContext::block_path): the same tests and ops as
// the per-sample path, a row of eight samples at a time. Returns the mask of
// samples that passed.
inline uint64_t depthStencilBlock(const DrawContext& ctx, int face, DepthStencilSurface& ds, int ox,
                                  int oy, uint64_t mask, const uint32_t* keys) {
  using namespace simd;
  const DrawContext::AffineStencilOp p_op = ctx.stencil_pass_op[face];
  const DrawContext::AffineStencilOp f_op = ctx.stencil_zfail_op[face];
  const u8 pa = splat<u8>(p_op.a), px = splat<u8>(p_op.x), pd = splat<u8>(p_op.d);
  const u8 fa = splat<u8>(f_op.a), fx = splat<u8>(f_op.x), fd = splat<u8>(f_op.d);
  const u8 wm = splat<u8>(ctx.stencil_face[face].write_mask);
  const CompareFunc func = ctx.depth_test ? ctx.depth_func : CompareFunc::Always;
  uint64_t passed = 0;
  u8 lo = splat<u8>(UINT32_MAX), hi = splat<u8>(0);  // block summary, when depth is written
  for (int j = 0; j < 8; ++j) {
    uint32_t* drow = ds.depthRow(oy + j) + ox;
    const u8 d = load<u8>(drow);
    const unsigned m = static_cast<unsigned>(mask >> (8 * j)) & 0xffu;
    if (m == 0) {
      lo = minOf(lo, d), hi = maxOf(hi, d);
      continue;
    }
    const i8 cov = laneMask8(m);
    const u8 k = load<u8>(keys + 8 * j);
    const i8 pass = compareAs(func, k, d) & cov;
    if (ctx.depth_write) {
      const u8 nd = select(pass, k, d);
      store(drow, nd);
      lo = minOf(lo, nd), hi = maxOf(hi, nd);
    }
    if (ctx.stencil_test) {
      uint8_t* srow = ds.stencilRow(oy + j) + ox;
      const u8 st = __builtin_convertvector(load<b8>(srow), u8);
      const u8 via_pass = (((st & pa) ^ px) + pd) & 0xffu;
      const u8 via_fail = (((st & fa) ^ fx) + fd) & 0xffu;
      const u8 next = (st & ~wm) | (select(pass, via_pass, via_fail) & wm);
      store(srow, __builtin_convertvector(select(cov, next, st), b8));
    }
    passed |= uint64_t{bitsOf(pass)} << (8 * j);
  }
  if (ctx.depth_write) {
    uint32_t l = lo[0], u = hi[0];
    for (int i = 1; i < 8; ++i)
      l = std::min(l, lo[i]), u = std::max(u, hi[i]);
    ds.setBlockSummary(ox >> kBlockShift, oy >> kBlockShift, l, u);
  }
  return passed;
}

}  // namespace raster::detail
