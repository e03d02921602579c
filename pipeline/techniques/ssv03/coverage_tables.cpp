#include "pipeline/techniques/ssv03/coverage_tables.hpp"

#include <cmath>
#include <cstring>

#include <oneapi/tbb/parallel_for.h>

#include "pipeline/geometry/deterministic_math.hpp"
#include "shaders_cpp/ssv03/edge_coverage.hpp"

namespace pipeline {
namespace {

constexpr int kCubeSize = 128;
constexpr int kSectorSize = 256;

void put16(raster::ColorSurface& s, int x, int y, double unit) {
  const auto v = static_cast<uint16_t>(std::nearbyint(std::clamp(unit, 0.0, 1.0) * 65535.0));
  std::memcpy(s.row(y) + 2 * x, &v, 2);
}

void put8(raster::ColorSurface& s, int x, int y, double unit) {
  s.row(y)[x] = static_cast<uint8_t>(std::nearbyint(std::clamp(unit, 0.0, 1.0) * 255.0));
}

double tableAngle(int i) {
  return -kPi + 2.0 * kPi * i / (kSectorSize - 1);
}

// Texel (i, j) = value(theta_i, theta_j) in an R16_UNORM or R8_UNORM table.
raster::ColorSurface sectorTable(raster::ColorFormat format, double (*value)(double, double)) {
  raster::ColorSurface s(kSectorSize, kSectorSize, format);
  for (int j = 0; j < kSectorSize; ++j) {
    for (int i = 0; i < kSectorSize; ++i) {
      const double v = value(tableAngle(i), tableAngle(j));
      if (format == raster::ColorFormat::R16_UNORM) {
        put16(s, i, j, v);
      } else {
        put8(s, i, j, v);
      }
    }
  }
  return s;
}

}  // namespace

double sphereSectorValue(double a, double b) {
  double d = std::fabs(a - b);
  if (d > kPi) d = 2.0 * kPi - d;
  return d / kPi;
}

double squareSectorValue(double a, double b) {
  const SinCos sa = deterministicSinCos(a), sb = deterministicSinCos(b);
  return 2.0 *
         shaders::squareSectorFraction(glm::dvec2(sa.cos, sa.sin), glm::dvec2(sb.cos, sb.sin));
}

const AngleCubeMap& angleCubeMap() {
  static const AngleCubeMap kCube = [] {
    AngleCubeMap m;
    for (int f = 0; f < 6; ++f) {
      m.faces[f] = std::make_unique<raster::ColorSurface>(kCubeSize, kCubeSize,
                                                          raster::ColorFormat::R16_UNORM);
      for (int j = 0; j < kCubeSize; ++j) {
        for (int i = 0; i < kCubeSize; ++i) {
          // The GL face table (precision.md section 12) inverted.
          const glm::dvec3 r = raster::cubeTexelDirection(f, i, j, kCubeSize);
          put16(*m.faces[f], i, j, (deterministicAtan2(r.y, r.x) + kPi) / (2.0 * kPi));
        }
      }
    }
    m.texture = raster::Texture::cube({m.faces[0].get(), m.faces[1].get(), m.faces[2].get(),
                                       m.faces[3].get(), m.faces[4].get(), m.faces[5].get()});
    return m;
  }();
  return kCube;
}

const raster::ColorSurface& sphereSectorTable() {
  static const raster::ColorSurface kTable =
      sectorTable(raster::ColorFormat::R16_UNORM, sphereSectorValue);
  return kTable;
}

const raster::ColorSurface& squareSectorTable() {
  static const raster::ColorSurface kTable =
      sectorTable(raster::ColorFormat::R8_UNORM, squareSectorValue);
  return kTable;
}

raster::ColorSurface splitTable(const shaders::CarryPacking& packing) {
  raster::ColorSurface s(1024, 1, raster::ColorFormat::RGBA8_UNORM);
  const int64_t max = packing.maxValue();
  for (int i = 0; i < 1024; ++i) {
    // round(i max / 1023) in integers: (2 i max + 1023) / 2046.
    const int64_t value = (2 * i * max + 1023) / 2046;
    uint8_t* t = s.row(0) + 4 * i;
    for (int c = 0; c < 4; ++c)
      t[c] = static_cast<uint8_t>(packing.digit(value, c));
  }
  return s;
}

double coverageLatticeCoordinate(int i) {
  return (2.0 * i - (kCoverageLattice - 1)) / (kCoverageLattice - 1);
}

raster::ColorSurface coverageTable4D(const shaders::EmissionGrid<double>& grid) {
  constexpr int n = kCoverageLattice, ends = n * n;
  raster::ColorSurface s(n * n, n * n, raster::ColorFormat::R8_UNORM);
  // Entry (k0, k1), k = j n + i, computed once for k0 <= k1 and mirrored.
  tbb::parallel_for(0, ends, [&](int k0) {
    const glm::dvec2 p0(coverageLatticeCoordinate(k0 % n), coverageLatticeCoordinate(k0 / n));
    for (int k1 = k0; k1 < ends; ++k1) {
      const glm::dvec2 p1(coverageLatticeCoordinate(k1 % n), coverageLatticeCoordinate(k1 / n));
      const double v = shaders::emissionBeyondSegment(grid, p0, p1);
      put8(s, (k0 % n) * n + k1 % n, (k0 / n) * n + k1 / n, v);
      put8(s, (k1 % n) * n + k0 % n, (k1 / n) * n + k0 / n, v);
    }
  });
  return s;
}

}  // namespace pipeline
