// The textures of dcs08's programs, built on the CPU from the sample
// pattern (sample_pattern.hpp), in the formats of the slides:
//   the sample texture: RGBA32F, 8 samples a texel at 1 byte a coordinate
//     (channel c of texel k holds samples 8k + 2c and 8k + 2c + 1 as the
//     bytes x0 | y0 << 8 | x1 << 16 | y1 << 24, bit for bit), or 2 samples
//     a texel as exact floats (x0, y0, x1, y1);
//   the decorrelation tile: RGBA32F, one 2x2 matrix a texel;
//   the edge LUT, the slides' discrete coverage: a cube map of six
//     sector x sector RGBA32F faces, each texel the 128-bit mask of the
//     samples strictly left of the ray along its direction's (x, y), and a
//     line x line RGBA32F table over q in [-range, range]^2 (range 1 for the
//     disk, sqrt 2 for the square, or the farthest stored sample if beyond),
//     each texel the mask of the samples s with s . q > q . q, q its centre.
//     The slides' sizes: 64 and 512.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "pipeline/geometry/sample_pattern.hpp"
#include "raster/surface.hpp"
#include "raster/texture.hpp"

namespace pipeline {

raster::ColorSurface sampleTexture(const SamplePattern& pattern);
raster::ColorSurface decorrelationTexture(const SamplePattern& pattern);  // 1 x 1 without a tile

struct EdgeLut {
  std::array<std::unique_ptr<raster::ColorSurface>, 6> sector_faces;
  raster::ColorSurface line{1, 1, raster::ColorFormat::RGBA32F};
  raster::Texture sector, line_texture;
  float line_range = 1.0f;
  EdgeLut() = default;
  EdgeLut(const EdgeLut&) = delete;  // its textures point into itself
  EdgeLut& operator=(const EdgeLut&) = delete;
};
// Built in parallel over rows (texels are independent).
std::unique_ptr<EdgeLut> edgeLut(const SamplePattern& pattern, int sector_size, int line_size,
                                 int threads);
// The same, kept between frames: a table depends only on the pattern's
// points and the sizes, so the last few built (4) are reused while a
// program runs (an animation, the bench's runs); `reused` says whether
// this one was.
std::shared_ptr<const EdgeLut> cachedEdgeLut(const SamplePattern& pattern, int sector_size,
                                             int line_size, int threads, bool& reused);
// Forgets every kept table (tests that count reuse start from it).
void clearEdgeLutCache();

}  // namespace pipeline
