// Copies channel 0 of a texture's texel at the fragment's own pixel into
// colour target 0 (scaled): the resolve pass from an accumulation target to
// the V buffer, on the emulated GPU rather than on the CPU.
#pragma once

#include <array>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"
#include "shaders_cpp/lanes.hpp"

namespace shaders {

struct CopyTexel {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* source = nullptr;
  float scale = 1.0f;
  auto sampledTextures() const { return std::array{source}; }
  // One sample or a block row's eight lanes (raster/fragment_lanes.hpp), one body.
  template <class In, class Out>
  void operator()(const In& in, Out& out) const {
    using F = lanes::LaneOf<In>;
    const F v = lanes::fetchRedAtPixel(*source, in) * scale;
    lanes::writeColor(out, 0, lanes::Vec4<F>{v, v, v, v});
  }
};

}  // namespace shaders
