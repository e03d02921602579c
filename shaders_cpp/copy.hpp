// Copies channel 0 of a texture's texel at the fragment's own pixel into
// colour target 0 (scaled): the resolve pass from an accumulation target to
// the V buffer, on the emulated GPU rather than on the CPU.
#pragma once

#include <array>

#include "raster/fragment.hpp"
#include "raster/texture.hpp"

namespace shaders {

struct CopyTexel {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  const raster::Texture* source = nullptr;
  float scale = 1.0f;
  auto sampledTextures() const { return std::array{source}; }
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<1>& out) const {
    out.color[0] = glm::vec4(source->fetch(in.x, in.y).r * scale);
  }
};

}  // namespace shaders
