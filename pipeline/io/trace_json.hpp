// A pixel history (raster/pixel_trace.hpp) as JSON: one object per fragment
// with its pass, draw, primitive, fate, depth and stencil before and after,
// the program's outputs and each written target's before/after and flags.
#pragma once

#include <nlohmann/json.hpp>

#include "raster/pixel_trace.hpp"

namespace pipeline {

nlohmann::json traceJson(const raster::PixelTrace& trace);

}  // namespace pipeline
