// Binning: each set-up triangle is appended to the bin of every tile it may
// cover, in submission order, so that a tile worker later sees its triangles
// in exactly the order they were drawn. Tiles the triangle's bounding box
// overlaps but one of its edges excludes are not binned.
#pragma once

#include <cstdint>
#include <vector>

#include "raster/setup_triangle.hpp"

namespace raster {

class TileBins {
 public:
  // Resets for a surface of width x height in tiles of tile_size (a power of two).
  void reset(int width, int height, int tile_size);
  void add(uint32_t index, const SetupTriangle& tri);

  int tileSize() const { return 1 << shift_; }
  int tilesX() const { return tiles_x_; }
  int tilesY() const { return tiles_y_; }
  const std::vector<uint32_t>& bin(int tile) const { return bins_[tile]; }
  // Tiles with a non-empty bin, in ascending tile order.
  std::vector<int> nonEmptyTiles() const;

 private:
  int shift_ = 6, tiles_x_ = 0, tiles_y_ = 0;
  std::vector<std::vector<uint32_t>> bins_;
};

}  // namespace raster
