// Encoding and decoding of one texel of any colour format: the bytes of a
// surface to and from float (or integer) RGBA. Missing channels read as
// (0, 0, 0, 1), as GL and D3D define.
#pragma once

#include <cstdint>
#include <cstring>
#include <glm/vec4.hpp>

#include "raster/convert.hpp"
#include "raster/format.hpp"

namespace raster {

namespace detail {
template <class T>
inline T loadAs(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
template <class T>
inline void storeAs(uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}
}  // namespace detail

// Float view: UNORM -> i / (2^n - 1) (or under `unorm`, convert.hpp), half ->
// float, float as is, integers as their value.
inline glm::vec4 decodeTexel(ColorFormat f, const uint8_t* p,
                             UnormDecode unorm = UnormDecode::Divide) {
  const FormatInfo fi = formatInfo(f);
  glm::vec4 v(0.0f, 0.0f, 0.0f, 1.0f);
  for (int c = 0; c < fi.channels; ++c) {
    switch (fi.kind) {
      case ChannelKind::Unorm:
        v[c] = fi.bits == 8 ? floatFromUnorm(p[c], 8, unorm)
                            : floatFromUnorm(detail::loadAs<uint16_t>(p + 2 * c), 16, unorm);
        break;
      case ChannelKind::Half:
        v[c] = floatFromHalf(detail::loadAs<uint16_t>(p + 2 * c));
        break;
      case ChannelKind::Float:
        v[c] = detail::loadAs<float>(p + 4 * c);
        break;
      case ChannelKind::Sint:
        v[c] = fi.bits == 8 ? static_cast<float>(static_cast<int8_t>(p[c]))
                            : static_cast<float>(detail::loadAs<int16_t>(p + 2 * c));
        break;
      case ChannelKind::Uint:
        v[c] = static_cast<float>(detail::loadAs<uint32_t>(p + 4 * c));
        break;
    }
  }
  return v;
}

// Integer view of integer formats (others: 0); R32_UINT's bits as int64.
inline int64_t decodeInteger(ColorFormat f, const uint8_t* p, int c) {
  if (f == ColorFormat::R16_SINT) return c == 0 ? detail::loadAs<int16_t>(p) : (c == 3 ? 1 : 0);
  if (f == ColorFormat::R8_SINT) return c == 0 ? static_cast<int8_t>(p[0]) : (c == 3 ? 1 : 0);
  if (f == ColorFormat::R32_UINT) return c == 0 ? detail::loadAs<uint32_t>(p) : (c == 3 ? 1 : 0);
  return 0;
}

// Writes channel c of a non-integer format from float v under the model
// (UNORM: clamp and round; half: the model's rounding; float: as it is, a
// denormal too: data movement, which no model flushes).
inline void encodeChannel(ColorFormat f, uint8_t* p, int c, float v, const PrecisionModel& m) {
  const FormatInfo fi = formatInfo(f);
  switch (fi.kind) {
    case ChannelKind::Unorm:
      if (fi.bits == 8) {
        p[c] = static_cast<uint8_t>(unormFromFloat(v, 8, m.unorm_rounding));
      } else {
        detail::storeAs<uint16_t>(p + 2 * c,
                                  static_cast<uint16_t>(unormFromFloat(v, 16, m.unorm_rounding)));
      }
      break;
    case ChannelKind::Half:
      detail::storeAs<uint16_t>(p + 2 * c, halfFromFloat(v, m.half_rounding));
      break;
    case ChannelKind::Float:
      detail::storeAs<float>(p + 4 * c, v);  // a store moves bits: arithmetic flushed its own
      break;
    case ChannelKind::Sint:
    case ChannelKind::Uint:
      break;
  }
}

// Writes an integer format's single channel: R16_SINT into [-32768, 32767],
// R8_SINT into [-128, 127], R32_UINT into [0, 2^32 - 1], by the model's
// overflow policy.
inline void encodeInteger(ColorFormat f, uint8_t* p, int64_t v, IntegerOverflow policy) {
  if (f == ColorFormat::R8_SINT) {
    p[0] = static_cast<uint8_t>(static_cast<int8_t>(integerOverflow(v, -128, 127, policy)));
  } else if (f == ColorFormat::R16_SINT) {
    detail::storeAs<int16_t>(p, static_cast<int16_t>(integerOverflow(v, -32768, 32767, policy)));
  } else if (f == ColorFormat::R32_UINT) {
    detail::storeAs<uint32_t>(p,
                              static_cast<uint32_t>(integerOverflow(v, 0, 4294967295ll, policy)));
  }
}

}  // namespace raster
