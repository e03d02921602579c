// The primitive stage of a draw: assemble triangles from shaded vertices,
// drop non-finite ones, reject or clip against the clip volume, cull by
// facing, set up and bin. Runs once per draw on the calling thread, in
// submission order; everything after it is per tile.
#pragma once

#include <cstdint>
#include <span>

#include "raster/bin.hpp"
#include "raster/clip.hpp"
#include "raster/counters.hpp"
#include "raster/plane_memory.hpp"
#include "raster/setup_triangle.hpp"

namespace raster {

// Plane storage: a large draw's arrays are on huge pages and, freed, pooled
// for the next frame's (plane_memory.hpp: the first frame's faults).
struct PrimitiveBatch {
  Plane<SetupTriangle> triangles;
  Plane<float> varyings;  // arena the triangles' `varyings` offsets point into
  void clear() {
    triangles.clear();
    varyings.clear();
  }
};

// vertices: shaded vertices, `stride` floats each ([x, y, z, w, varyings...]).
// indices: three per triangle, already checked to be in range.
void runPrimitiveStage(std::span<const float> vertices, int stride,
                       std::span<const uint32_t> indices, const WindowTransform& transform,
                       const ClipPlanes& planes, PrimitiveBatch& batch, TileBins& bins,
                       DrawCounters& counters);

}  // namespace raster
