// The lookup tables of the optimized soft shadow volume programs (Assarsson
// et al. 2003, sections 4.2 and 6), at the paper's sizes and formats,
// computed once in double (deterministic_math.hpp) and quantised by the
// formats' UNORM rule:
//   the atan2 cube map: six 128 x 128 R16_UNORM faces, each texel
//     (atan2(y, x) + pi) / (2 pi) of its centre's direction;
//   the sphere's sector table: 256 x 256 R16_UNORM, texel (i, j) twice the
//     disk's fraction in the minor sector between the angles
//     theta_i = -pi + 2 pi i / 255 and theta_j (so 1 is the half disk);
//   the rect's sector table: 256 x 256 R8_UNORM, the same for the unit
//     square (angles in the square's own coordinates, so one table serves
//     every aspect);
//   the split table: 1024 x 1 RGBA8, entry i the digits of
//     round(i max / 1023), max = 2^(channels data_bits) - 1, data_bits per
//     channel, R the least significant;
//   a textured rect light's 4D coverage table (the paper's 1 MB
//     single-colour table): 32^4 R8_UNORM texels as a 1024 x 1024 atlas of
//     32 x 32 tiles, tile (i0, j0) for an edge end p0 at the lattice point
//     (-1 + 2 i0 / 31, -1 + 2 j0 / 31), texel (i1, j1) in it for p1, holding
//     the light's emission beyond the segment p0 p1 (textured_coverage.hpp).
#pragma once

#include <array>
#include <memory>

#include "raster/surface.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/packing.hpp"
#include "shaders_cpp/ssv03/textured_coverage.hpp"

namespace pipeline {

struct AngleCubeMap {
  std::array<std::unique_ptr<raster::ColorSurface>, 6> faces;
  raster::Texture texture;
};

// Built on first use, then shared (read-only).
const AngleCubeMap& angleCubeMap();
const raster::ColorSurface& sphereSectorTable();
const raster::ColorSurface& squareSectorTable();

// The minor angle between theta_a and theta_b over pi, in [0, 1]; and the
// unit square's area in the minor sector between them over 2 (half the
// square is 1): the tables' contents before quantisation.
double sphereSectorValue(double theta_a, double theta_b);
double squareSectorValue(double theta_a, double theta_b);

// The digits of round(i max / 1023) for i = 0..1023, by the public packing:
// a single term is quantised to 1/1023 of max however many bits max has.
raster::ColorSurface splitTable(const shaders::CarryPacking& packing);

inline constexpr int kCoverageLattice = 32;
double coverageLatticeCoordinate(int i);  // -1 + 2 i / 31
// Built in parallel (entries are independent: the same bytes for any thread
// count); symmetric in the two ends.
raster::ColorSurface coverageTable4D(const shaders::EmissionGrid<double>& grid);

}  // namespace pipeline
