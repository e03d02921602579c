// BlendProbe: the emulated output merger without a scene, for unit-testing
// packing arithmetic. Make a target of a format and size, set a blend state
// and a precision model, blend fragment values into chosen pixels (through
// the same merger draws use), or draw a quad with a fragment program, and
// read the texels back.
#pragma once

#include <cstdint>
#include <glm/vec4.hpp>
#include <span>
#include <vector>

#include "raster/blend_target.hpp"
#include "raster/device.hpp"
#include "raster/surface.hpp"

namespace raster {

class BlendProbe {
 public:
  BlendProbe(ColorFormat format, int width, int height, PrecisionModel model = referenceModel());

  void setBlend(const BlendState& blend, const glm::vec4& constant = glm::vec4(0.0f));

  // One fragment of value v (integer formats: iv) merged into pixel (x, y).
  void blend(int x, int y, const glm::vec4& v);
  void blendInteger(int x, int y, int32_t iv);
  void blend(int x, int y, std::span<const glm::vec4> values);

  // The pixels [x0, x1) x [y0, y1) drawn by a fragment program (full pipeline).
  template <FragmentProgram FS>
  DrawCounters drawRect(int x0, int y0, int x1, int y1, const FS& fs);

  glm::vec4 texel(int x, int y) const { return surface_.texel(x, y); }
  const uint8_t* texelBytes(int x, int y) const {
    return surface_.row(y) + static_cast<size_t>(x) * bytesPerPixel(surface_.format());
  }
  ColorSurface& surface() { return surface_; }
  const PrecisionModel& model() const { return model_; }

 private:
  struct Clip {
    VertexOutput<0> operator()(const glm::vec4& p) const { return {p, {}}; }
  };
  void checkPixel(int x, int y) const;
  void merge(int x, int y, const glm::vec4& v,
             int32_t iv);  // one fragment, through writeTargetBlock

  ColorSurface surface_;
  PrecisionModel model_;
  TargetContext target_;
  PipelineState state_;
  Device device_;
};

template <FragmentProgram FS>
DrawCounters BlendProbe::drawRect(int x0, int y0, int x1, int y1, const FS& fs) {
  const float w = static_cast<float>(surface_.width()), h = static_cast<float>(surface_.height());
  auto ndc = [&](int x, int y) {
    return glm::vec4(2.0f * static_cast<float>(x) / w - 1.0f,
                     1.0f - 2.0f * static_cast<float>(y) / h, 0.0f, 1.0f);
  };
  const std::vector<glm::vec4> quad = {ndc(x0, y0), ndc(x1, y0), ndc(x1, y1),
                                       ndc(x0, y0), ndc(x1, y1), ndc(x0, y1)};
  Framebuffer fb;
  fb.color[0] = &surface_;
  return device_.draw(fb, state_, std::span<const glm::vec4>(quad), Clip{}, fs);
}

}  // namespace raster
