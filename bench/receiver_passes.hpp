// The per-frame passes of wedge02 and ssv03 that read or write one value per
// receiver pixel, on the default scene (data/scenes/default.json) at
// 512 x 512, each beside llvmpipe running the same pass with a GLSL 1.20
// program of the same arithmetic:
// - frame/receiver_positions (ssv03's "receiver positions"): the receivers
//   drawn with depth EQUAL against the prepass, their world positions
//   (shaders::WorldPosition) written to RGBA32F, the target cleared first.
// - frame/li_resolve (wedge02's "resolve"): the same draws reading a
//   light-intensity buffer at the pixel (R16_SINT here, RGBA32F for llvmpipe,
//   the same integers), V = clamp(LI, 0, k) / k into R32F, with the clamp
//   counters the frame keeps (shaders::LightIntensityResolve).
// - frame/depth_copy (wedge02's "depth copy"): a full-screen quad writing
//   the prepass depth into R32F (shaders::CopyTexel from the D24 depth;
//   llvmpipe reads the same depths from an RGBA32F texture).
// The prepass is drawn once, outside the timing. Items are fragments
// shaded. Each llvmpipe case compares its output with penumbra's, pixel by
// pixel, and fails when they differ (pixels_off).
#pragma once

#include <benchmark/benchmark.h>

namespace bench {

// range(0): worker threads.
void penumbraReceiverPositions(benchmark::State& state);
void llvmpipeReceiverPositions(benchmark::State& state);
void penumbraLiResolve(benchmark::State& state);
void llvmpipeLiResolve(benchmark::State& state);
void penumbraDepthCopy(benchmark::State& state);
void llvmpipeDepthCopy(benchmark::State& state);

}  // namespace bench
