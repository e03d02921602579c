// Colour formats of render targets and textures: what a texel holds and how
// many bytes it takes. The arithmetic of each channel kind (conversions,
// blending) is in convert.hpp and blend.hpp.
#pragma once

#include <cstdint>

namespace raster {

enum class ColorFormat : uint8_t {
  RGBA8_UNORM,
  R8_UNORM,
  R16_UNORM,
  R16_SINT,  // the signed 16-bit light-intensity buffer of the 2002 wedge paper
  RGBA16F,
  RG16F,
  R32F,
  RGBA32F,
  R32_UINT,
  R8_SINT,  // the 8-bit (stencil-width) light-intensity buffer the 2002 paper mentions
};
inline constexpr int kColorFormatCount = 10;

enum class ChannelKind : uint8_t { Unorm, Sint, Uint, Half, Float };

struct FormatInfo {
  ChannelKind kind;
  int channels;  // stored channels, R first; missing ones read as (0, 0, 0, 1)
  int bits;      // per channel
  int bytes_per_pixel;
  const char* name;
};

constexpr FormatInfo formatInfo(ColorFormat f) {
  switch (f) {
    case ColorFormat::RGBA8_UNORM:
      return {ChannelKind::Unorm, 4, 8, 4, "RGBA8_UNORM"};
    case ColorFormat::R8_UNORM:
      return {ChannelKind::Unorm, 1, 8, 1, "R8_UNORM"};
    case ColorFormat::R16_UNORM:
      return {ChannelKind::Unorm, 1, 16, 2, "R16_UNORM"};
    case ColorFormat::R16_SINT:
      return {ChannelKind::Sint, 1, 16, 2, "R16_SINT"};
    case ColorFormat::RGBA16F:
      return {ChannelKind::Half, 4, 16, 8, "RGBA16F"};
    case ColorFormat::RG16F:
      return {ChannelKind::Half, 2, 16, 4, "RG16F"};
    case ColorFormat::R32F:
      return {ChannelKind::Float, 1, 32, 4, "R32F"};
    case ColorFormat::RGBA32F:
      return {ChannelKind::Float, 4, 32, 16, "RGBA32F"};
    case ColorFormat::R8_SINT:
      return {ChannelKind::Sint, 1, 8, 1, "R8_SINT"};
    case ColorFormat::R32_UINT:
      return {ChannelKind::Uint, 1, 32, 4, "R32_UINT"};
  }
  return {ChannelKind::Unorm, 0, 0, 0, "?"};
}

inline constexpr bool isIntegerFormat(ColorFormat f) {
  return formatInfo(f).kind == ChannelKind::Sint || formatInfo(f).kind == ChannelKind::Uint;
}

}  // namespace raster
