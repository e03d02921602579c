#include "raster/blend_probe.hpp"

#include <string>

namespace raster {

BlendProbe::BlendProbe(ColorFormat format, int width, int height, PrecisionModel model)
    : surface_(width, height, format), model_(model), device_({.threads = 1, .precision = model}) {
  validateModel(model);
  target_.surface = &surface_;
  target_.model = model_;
}

void BlendProbe::setBlend(const BlendState& blend, const glm::vec4& constant) {
  PipelineState s = state_;
  s.blend[0] = blend;
  s.blend_constant = {constant.r, constant.g, constant.b, constant.a};
  validateState(s);  // unknown enums are refused here, as at a draw
  if (isIntegerFormat(surface_.format()) && !integerBlendSupported(blend)) {
    throw InvalidArgument("BlendProbe: integer formats blend with the factors One and Zero only");
  }
  state_ = s;
  target_.blend = blend;
  target_.constant = constant;
}

void BlendProbe::checkPixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= surface_.width() || y >= surface_.height()) {
    throw InvalidArgument("BlendProbe: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                          ") is outside the " + std::to_string(surface_.width()) + "x" +
                          std::to_string(surface_.height()) + " target");
  }
}

void BlendProbe::merge(int x, int y, const glm::vec4& v, int32_t iv) {
  checkPixel(x, y);
  glm::vec4 color[64];
  glm::ivec4 icolor[64];
  const int bit = (y & 7) * 8 + (x & 7);
  color[bit] = v;
  icolor[bit] = glm::ivec4(iv);
  writeTargetBlock(target_, x & ~7, y & ~7, uint64_t{1} << bit, color, icolor);
}

void BlendProbe::blend(int x, int y, const glm::vec4& v) {
  merge(x, y, v, 0);
}

void BlendProbe::blendInteger(int x, int y, int32_t iv) {
  merge(x, y, glm::vec4(0.0f), iv);
}

void BlendProbe::blend(int x, int y, std::span<const glm::vec4> values) {
  for (const glm::vec4& v : values)
    blend(x, y, v);
}

}  // namespace raster
