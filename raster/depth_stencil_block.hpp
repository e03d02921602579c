// The vectorized depth/stencil stage of a whole 8x8 block, four samples at a
// time: for NullFragment draws the depth test, depth write and stencil ops,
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
  const u4 rmask = splat<u4>(sf.read_mask);
  const u4 ref = splat<u4>(uint32_t{sf.ref} & sf.read_mask);
  const CompareFunc sfunc = ctx.stencil_test ? sf.func : CompareFunc::Always;
  const CompareFunc dfunc = ctx.depth_func;
  EarlyTestMasks r;
  for (int j = 0; j < 8; ++j) {
    const unsigned m = static_cast<unsigned>(mask >> (8 * j)) & 0xffu;
    if (m == 0) continue;
    const uint32_t* drow = ds.depthRow(oy + j) + ox;
    const uint8_t* srow = ds.stencilRow(oy + j) + ox;
    for (int h = 0; h < 2; ++h) {
      const unsigned mh = (m >> (4 * h)) & 0xfu;
      if (mh == 0) continue;
      const int at = 8 * j + 4 * h;
      const u4 st = __builtin_convertvector(load<b4>(srow + 4 * h), u4);
      const i4 s_pass = compareAs(sfunc, ref, st & rmask);
      // Without a depth test the keys were never computed.
      const i4 d_pass = ctx.depth_test
                            ? compareAs(dfunc, load<u4>(keys + at), load<u4>(drow + 4 * h))
                            : splat<i4>(-1);
      const uint64_t s_bits = bitsOf(s_pass), d_bits = bitsOf(d_pass);
      r.stencil_failed |= (mh & ~s_bits) << at;
      r.depth_failed |= (mh & s_bits & ~d_bits) << at;
      r.passed |= (mh & s_bits & d_bits) << at;
    }
  }
  return r;
}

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
  auto depthPass = [func](u4 k, u4 d) { return compareAs(func, k, d); };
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
