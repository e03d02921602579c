// flood04's 2D coverage texture (Arvo et al. 2004, section 3.3): V through
// one occluder point depends only on where the line meets the light's
// plane, so a table indexed by that point replaces the cap's arithmetic.
// Texel (i, j) of an N x N table covers the light's disk in units of its
// radius: its centre (x, y) = (2 (i + 1/2) / N - 1, 2 (j + 1/2) / N - 1)
// holds the cap of the unit disk beyond the chord at u = |(x, y)| (0 past
// the rim), computed in double with deterministicAtan2 and rounded once
// into the format (R8_UNORM, R16_UNORM or R32F). The programs filter it
// with the device's rule (bilinear, 8-bit sub-texel weights by default), so
// the lookup's quantisation is part of V.
#pragma once

#include <memory>

#include "raster/precision_model.hpp"
#include "raster/surface.hpp"

namespace pipeline {

std::unique_ptr<raster::ColorSurface> floodCoverageTable(int size, raster::ColorFormat format,
                                                         const raster::PrecisionModel& model);

}  // namespace pipeline
