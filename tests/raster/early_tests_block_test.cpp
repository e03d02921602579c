// The early tests of a whole block at once (raster/depth_stencil_block.hpp,
// earlyTestsBlock): for every stencil and depth function, read masks and
// references, each covered sample's fate is the per-sample rule's, (ref &
// read_mask) FUNC (stored & read_mask) first, then key FUNC stored depth.
#include <gtest/gtest.h>

#include <cstdint>

#include "raster/depth_stencil.hpp"
#include "raster/depth_stencil_block.hpp"
#include "tests/support/random_triangles.hpp"

namespace {

using raster::CompareFunc;

constexpr CompareFunc kFuncs[] = {
    CompareFunc::Never,   CompareFunc::Less,     CompareFunc::Equal,        CompareFunc::LessEqual,
    CompareFunc::Greater, CompareFunc::NotEqual, CompareFunc::GreaterEqual, CompareFunc::Always};

TEST(EarlyTestsBlock, EverySamplesFateIsTheStencilThenDepthRule) {
  testing_support::Pcg32 rng(41);
  raster::DepthStencilSurface ds(16, 16, raster::DepthFormat::D24_UNORM_S8_UINT);
  int checked = 0, stencil_fails = 0, depth_fails = 0, passes = 0;
  for (int round = 0; round < 12; ++round) {
    // Few distinct values, so that equal keys and equal stencil bytes occur.
    for (int y = 0; y < 16; ++y) {
      for (int x = 0; x < 16; ++x) {
        ds.depthRow(y)[x] = static_cast<uint32_t>(rng.range(0, 4) << 20);
        ds.stencilRow(y)[x] = static_cast<uint8_t>(rng.range(0, 4) * 0x41);
      }
    }
    uint32_t keys[64];
    for (uint32_t& k : keys)
      k = static_cast<uint32_t>(rng.range(0, 4) << 20);
    const uint64_t mask = round == 0 ? ~uint64_t{0} : (uint64_t{rng.next()} << 32 | rng.next());
    const int ox = 8 * static_cast<int>(rng.range(0, 1)),
              oy = 8 * static_cast<int>(rng.range(0, 1));
    for (const bool stencil : {false, true}) {
      for (const bool depth : {false, true}) {
        for (const CompareFunc sfunc : kFuncs) {
          for (const CompareFunc dfunc : kFuncs) {
            raster::DrawContext ctx;
            ctx.stencil_test = stencil;
            ctx.depth_test = depth;
            ctx.depth_func = dfunc;
            const int face = static_cast<int>(rng.range(0, 1));
            raster::StencilFaceState& sf = ctx.stencil_face[face];
            sf.func = sfunc;
            sf.ref = static_cast<uint8_t>(rng.range(0, 4) * 0x41);
            sf.read_mask = static_cast<uint8_t>(round % 3 == 0 ? 0xff : rng.range(0, 255));
            const raster::detail::EarlyTestMasks t =
                raster::detail::earlyTestsBlock(ctx, face, ds, ox, oy, mask, keys);
            for (int bit = 0; bit < 64; ++bit) {
              const int x = ox + (bit & 7), y = oy + (bit >> 3);
              const bool covered = (mask >> bit & 1u) != 0;
              const bool s_ok = !stencil || raster::stencilTest(sf, ds.stencilAt(x, y));
              const bool d_ok = !depth || raster::compare(dfunc, keys[bit], ds.depthKeyAt(x, y));
              ASSERT_EQ((t.stencil_failed >> bit & 1u) != 0, covered && !s_ok) << bit;
              ASSERT_EQ((t.depth_failed >> bit & 1u) != 0, covered && s_ok && !d_ok) << bit;
              ASSERT_EQ((t.passed >> bit & 1u) != 0, covered && s_ok && d_ok) << bit;
              if (!covered) continue;
              ++checked;
              stencil_fails += !s_ok ? 1 : 0;
              depth_fails += s_ok && !d_ok ? 1 : 0;
              passes += s_ok && d_ok ? 1 : 0;
            }
          }
        }
      }
    }
  }
  // Every fate occurred many times.
  EXPECT_GT(checked, 10000);
  EXPECT_GT(stencil_fails, 1000);
  EXPECT_GT(depth_fails, 1000);
  EXPECT_GT(passes, 1000);
}

}  // namespace
