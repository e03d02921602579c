#include "raster/bin.hpp"

#include <algorithm>
#include <bit>

#include "raster/fixed_point.hpp"

namespace raster {

namespace {

// Largest value of edge e over the sample points of pixels [x0, x1] x [y0, y1]:
// a linear function is extreme at a corner.
int64_t edgeMaxOverRect(const EdgeFunction& e, int x0, int y0, int x1, int y1) {
  const int64_t px = pixelCenterFixed(e.a > 0 ? x1 : x0);
  const int64_t py = pixelCenterFixed(e.b > 0 ? y1 : y0);
  return e.a * px + e.b * py + e.c + e.bias;
}

}  // namespace

void TileBins::reset(int width, int height, int tile_size) {
  shift_ = std::countr_zero(static_cast<unsigned>(tile_size));
  tiles_x_ = (width + tile_size - 1) >> shift_;
  tiles_y_ = (height + tile_size - 1) >> shift_;
  bins_.resize(static_cast<size_t>(tiles_x_) * tiles_y_);
  for (auto& b : bins_)
    b.clear();
}

void TileBins::add(uint32_t index, const SetupTriangle& tri) {
  const int tx0 = tri.min_x >> shift_, tx1 = tri.max_x >> shift_;
  const int ty0 = tri.min_y >> shift_, ty1 = tri.max_y >> shift_;
  const bool single = tx0 == tx1 && ty0 == ty1;
  for (int ty = ty0; ty <= ty1; ++ty) {
    for (int tx = tx0; tx <= tx1; ++tx) {
      if (!single) {
        const int x0 = std::max(tx << shift_, tri.min_x),
                  x1 = std::min(((tx + 1) << shift_) - 1, tri.max_x);
        const int y0 = std::max(ty << shift_, tri.min_y),
                  y1 = std::min(((ty + 1) << shift_) - 1, tri.max_y);
        bool outside = false;
        for (const EdgeFunction& e : tri.edge)
          outside |= edgeMaxOverRect(e, x0, y0, x1, y1) < 0;
        if (outside) continue;
      }
      bins_[static_cast<size_t>(ty) * tiles_x_ + tx].push_back(index);
    }
  }
}

std::vector<int> TileBins::nonEmptyTiles() const {
  std::vector<int> tiles;
  for (size_t i = 0; i < bins_.size(); ++i) {
    if (!bins_[i].empty()) tiles.push_back(static_cast<int>(i));
  }
  return tiles;
}

}  // namespace raster
