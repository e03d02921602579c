#include "raster/counters.hpp"

#include <sstream>

namespace raster {

#define RASTER_COUNTER_FIELDS(X)                                                     \
  X(triangles_in)                                                                    \
  X(triangles_nonfinite)                                                             \
  X(triangles_outside)                                                               \
  X(triangles_clipped)                                                               \
  X(triangles_culled)                                                                \
  X(triangles_degenerate)                                                            \
  X(triangles_setup)                                                                 \
  X(tiles_touched)                                                                   \
  X(blocks_touched)                                                                  \
  X(blocks_full) X(blocks_hiz_rejected) X(fragments_rasterized) X(fragments_scissor) \
      X(fragments_hiz) X(fragments_depth_bounds) X(fragments_early_stencil)          \
          X(fragments_early_depth) X(fragments_shaded) X(fragments_discarded)        \
              X(fragments_late_stencil) X(fragments_late_depth) X(fragments_written)

DrawCounters& DrawCounters::operator+=(const DrawCounters& o) {
#define RASTER_ADD(f) f += o.f;
  RASTER_COUNTER_FIELDS(RASTER_ADD)
#undef RASTER_ADD
  return *this;
}

std::vector<std::pair<const char*, uint64_t>> DrawCounters::fields() const {
  std::vector<std::pair<const char*, uint64_t>> out;
#define RASTER_FIELD(f) out.emplace_back(#f, f);
  RASTER_COUNTER_FIELDS(RASTER_FIELD)
#undef RASTER_FIELD
  return out;
}

std::string DrawCounters::toString() const {
  std::ostringstream s;
// NOLINTNEXTLINE(bugprone-macro-parentheses): f is a field name, not an expression
#define RASTER_PRINT(f) s << #f << '=' << f << '\n';
  RASTER_COUNTER_FIELDS(RASTER_PRINT)
#undef RASTER_PRINT
  return s.str();
}

}  // namespace raster
