// The row form of a fragment program: the eight samples of one block row
// shaded at once, lane k being pixel (x + k, y). A program that also has this
// form (LaneFragmentProgram) is run a row at a time wherever the tests come
// before it (rasterize_tile.hpp); each lane must do exactly the IEEE
// operations of the program's one-sample form, so the two give the same bits
// (shaders_cpp/lanes.hpp writes both from one body). Lanes outside `mask`
// hold whatever the interpolation gave there (possibly NaN); a program may
// compute on them, but must not use them to address memory.
#pragma once

#include <array>
#include <cstdint>

#include "raster/fragment.hpp"
#include "raster/simd.hpp"

namespace raster {

template <int N>
struct FragmentLanes {  // NOLINT(clang-analyzer-optin.performance.Padding): N = 0 keeps z aligned
  std::array<simd::f8, N> varyings{};  // perspective-correct, as FragmentInput's
  simd::f8 z{};                        // window depth, as FragmentInput::z
  const PrecisionModel* model = nullptr;
  int x = 0, y = 0;   // lane 0's pixel
  unsigned mask = 0;  // bit k: lane k is shaded
  uint32_t primitive = 0;
  bool front_facing = true;
};

template <int T>
struct FragmentLanesOutput {
  std::array<std::array<simd::f8, 4>, T> color;  // [target][channel], lane k = pixel k
  // Zero until the program writes, as FragmentOutput. Stored channel by
  // channel rather than value-initialized: GCC zeroed the aggregate with
  // `rep stos` every row, and it cannot drop those stores when the program
  // writes every channel, as it drops these (bench/README.md, session 24).
  FragmentLanesOutput() {
    for (auto& target : color)
      target.fill(simd::f8{});
  }
};

// Integer outputs, discard and depth replacement stay one sample at a time.
template <class FS>
concept LaneFragmentProgram =
    FragmentProgram<FS> && !FS::traits.may_discard && !FS::traits.writes_depth &&
    requires(const FS& fs, const FragmentLanes<FS::traits.varyings>& in,
             FragmentLanesOutput<FS::traits.color_targets>& out) {
  fs(in, out);
};

}  // namespace raster
