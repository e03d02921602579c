// Deterministic per-draw counters: what a draw did and what it skipped. They
// do not depend on the machine, the thread count or the tile size, except
// tiles_touched (which counts tiles). Counting is a compile-time variant of the
// inner loop, chosen by DeviceConfig::counters: off, it costs nothing.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace raster {

struct DrawCounters {
  // Primitive stage.
  uint64_t triangles_in = 0;          // triangles submitted
  uint64_t triangles_nonfinite = 0;   // dropped: a vertex had a NaN or infinite coordinate
  uint64_t triangles_outside = 0;     // dropped: outside a clip plane or the render area
  uint64_t triangles_clipped = 0;     // needed real clipping
  uint64_t triangles_culled = 0;      // dropped by face culling
  uint64_t triangles_degenerate = 0;  // dropped: zero area after snapping
  uint64_t triangles_setup = 0;       // rasterized primitives (after clipping)
  // Tiles and 8x8 blocks.
  uint64_t tiles_touched = 0;        // tiles with at least one primitive binned
  uint64_t blocks_touched = 0;       // blocks with at least one covered sample
  uint64_t blocks_full = 0;          // of those, trivially accepted by the edge functions
  uint64_t blocks_hiz_rejected = 0;  // rejected whole by hierarchical depth
  // Fragments: rasterized = scissor + hiz + depth_bounds + early_stencil
  //   + early_depth + shaded;  shaded = discarded + late_stencil + late_depth + written.
  uint64_t fragments_rasterized = 0;
  uint64_t fragments_scissor = 0;
  uint64_t fragments_hiz = 0;
  uint64_t fragments_depth_bounds = 0;
  uint64_t fragments_early_stencil = 0;
  uint64_t fragments_early_depth = 0;
  uint64_t fragments_shaded = 0;
  uint64_t fragments_discarded = 0;
  uint64_t fragments_late_stencil = 0;
  uint64_t fragments_late_depth = 0;
  uint64_t fragments_written = 0;

  DrawCounters& operator+=(const DrawCounters& o);
  bool operator==(const DrawCounters&) const = default;
  std::string toString() const;  // "name=value" pairs, one per line
  // (name, value) of every counter, in declaration order.
  std::vector<std::pair<const char*, uint64_t>> fields() const;
};

}  // namespace raster
