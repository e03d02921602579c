// The output merger of one colour target: the staged fragment outputs of one
// 8x8 block blended into the target by its format's rules (blend.hpp) and
// written through the channel mask. Called once per target per block, so the
// format and blend mode are decided once per block, not per fragment.
#pragma once

#include <cstdint>
#include <glm/vec4.hpp>

#include "raster/blend.hpp"
#include "raster/format.hpp"
#include "raster/precision_model.hpp"

namespace raster {

class ColorSurface;

struct TargetContext {
  ColorSurface* surface = nullptr;
  uint8_t write_mask = 0xf;  // RGBA bits
  BlendState blend{};
  glm::vec4 constant{0.0f};
  PrecisionModel model{};
};

// color / icolor: 64 staged outputs, indexed j * 8 + i for sample (ox + i, oy + j);
// only the samples in `mask` are written. icolor feeds integer formats.
void writeTargetBlock(const TargetContext& t, int ox, int oy, uint64_t mask, const glm::vec4* color,
                      const glm::ivec4* icolor);

}  // namespace raster
