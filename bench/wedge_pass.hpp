// frame/wedge_pass: wedge02's penumbra-wedge pass on the default scene
// (data/scenes/default.json) at 512 x 512, the technique's default settings:
// the 338 closed wedge volumes drawn one draw each, front faces, depth LESS
// against the receivers' prepass depth (writes off, depth clamp, hierarchical
// depth), the wedge program (shaders_cpp/wedge02/penumbra_wedge.hpp) reading
// the receiver depth from an R32F texture, its values added. penumbra runs
// the pass as the frame does (R16_SINT light-intensity buffer, each value
// rounded); llvmpipe runs a GLSL 1.20 program of the same arithmetic into an
// R32F target (GL blends no integer target). Only the wedge draws are timed;
// items are wedges. The llvmpipe case checks that its light intensities are
// penumbra's, pixel by pixel within the rounding of the integer buffer.
#pragma once

#include <benchmark/benchmark.h>

namespace bench {

void penumbraWedgePass(benchmark::State& state);  // range(0): worker threads
void llvmpipeWedgePass(benchmark::State& state);

}  // namespace bench
