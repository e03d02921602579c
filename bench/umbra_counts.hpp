// frame/umbra_counts: ssv03's "hard shadow volumes (the umbra)" pass with
// its default targets: the z-pass volume sides of the default scene
// (shared/data/SCENE.md, the bunny's silhouette from the light centre) at
// 512 x 512, front faces into the outer target and back faces into the
// inner one, each a constant carry-packed count (the split table's last
// entry: 7 in every byte) added with ONE/ONE into RGBA8, depth LESS against
// the prepass without writes, depth clamp. Both targets are cleared each
// frame; the prepass is drawn once. penumbra draws both sides in one batch,
// as LightPasses::drawHardCounts does; llvmpipe draws them into its one
// RGBA8 buffer one after the other, reading nothing back. Items are
// fragments rasterized. The llvmpipe case compares both targets' bytes with
// penumbra's (pixels_off) and fails when more than 0.1% of the written
// pixels differ (umbra_counts.cpp says why any do).
#pragma once

#include <benchmark/benchmark.h>

namespace bench {

void penumbraUmbraCounts(benchmark::State& state);  // range(0): worker threads
void llvmpipeUmbraCounts(benchmark::State& state);

}  // namespace bench
