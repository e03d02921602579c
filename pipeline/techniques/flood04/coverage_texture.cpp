#include "pipeline/techniques/flood04/coverage_texture.hpp"

#include <cmath>

#include "pipeline/geometry/deterministic_math.hpp"
#include "raster/texel.hpp"
#include "shaders_cpp/flood04/flood_visibility.hpp"

namespace pipeline {

std::unique_ptr<raster::ColorSurface> floodCoverageTable(int size, raster::ColorFormat format,
                                                         const raster::PrecisionModel& model) {
  auto table = std::make_unique<raster::ColorSurface>(size, size, format);
  const int bpp = raster::bytesPerPixel(format);
  for (int j = 0; j < size; ++j) {
    for (int i = 0; i < size; ++i) {
      const double x = 2.0 * (i + 0.5) / size - 1.0, y = 2.0 * (j + 0.5) / size - 1.0;
      const double cap = shaders::capFraction(std::sqrt(x * x + y * y), deterministicAtan2);
      raster::encodeChannel(format, table->row(j) + i * bpp, 0, static_cast<float>(cap), model);
    }
  }
  return table;
}

}  // namespace pipeline
