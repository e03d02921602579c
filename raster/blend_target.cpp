#include "raster/blend_target.hpp"

#include <bit>

#include "raster/surface.hpp"
#include "raster/texel.hpp"

namespace raster {
namespace {

float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }  // NaN -> 0

template <class Fn>
void forEachSample(uint64_t mask, int ox, int oy, Fn&& fn) {
  while (mask != 0) {
    const int bit = std::countr_zero(mask);
    mask &= mask - 1;
    fn(bit, ox + (bit & 7), oy + (bit >> 3));
  }
}

// Float-evaluated blending for UNORM, half and float formats.
void floatBlock(const TargetContext& t, ColorFormat f, int ox, int oy, uint64_t mask, const glm::vec4* color) {
  const FormatInfo fi = formatInfo(f);
  const bool unorm = fi.kind == ChannelKind::Unorm;
  const Denormals den = t.model.denormals;
  const BlendState& b = t.blend;
  glm::vec4 k = t.constant;
  if (unorm) k = glm::vec4(clamp01(k.r), clamp01(k.g), clamp01(k.b), clamp01(k.a));
  ColorSurface& s = *t.surface;
  forEachSample(mask, ox, oy, [&](int bit, int x, int y) {
    uint8_t* p = s.row(y) + x * fi.bytes_per_pixel;
    glm::vec4 src = color[bit];
    for (int c = 0; c < 4; ++c) src[c] = unorm ? clamp01(src[c]) : applyDenormals(src[c], den);
    glm::vec4 r = src;
    if (b.enable) {
      glm::vec4 dst = decodeTexel(f, p);
      if (!unorm) {
        for (int c = 0; c < 4; ++c) dst[c] = applyDenormals(dst[c], den);
      }
      for (int c = 0; c < 4; ++c) {
        const bool alpha = c == 3;
        float sf = blendFactor(alpha ? b.src_alpha : b.src_color, c, src, dst, k);
        float df = blendFactor(alpha ? b.dst_alpha : b.dst_color, c, src, dst, k);
        if (unorm) sf = clamp01(sf), df = clamp01(df);
        r[c] = blendEquation(alpha ? b.alpha_op : b.color_op, src[c], sf, dst[c], df, den);
        if (unorm) r[c] = clamp01(r[c]);
      }
    }
    for (int c = 0; c < fi.channels; ++c) {
      if (t.write_mask & (1u << c)) encodeChannel(f, p, c, r[c], t.model);
    }
  });
}

// UNORM8 blending in 8-bit integers (the llvmpipe model).
void unorm8IntegerBlock(const TargetContext& t, ColorFormat f, int ox, int oy, uint64_t mask,
                        const glm::vec4* color) {
  const FormatInfo fi = formatInfo(f);
  const BlendState& b = t.blend;
  const UnormRounding rnd = t.model.unorm_rounding;
  uint8_t k[4];
  for (int c = 0; c < 4; ++c) k[c] = static_cast<uint8_t>(unormFromFloat(t.constant[c], 8, rnd));
  ColorSurface& s = *t.surface;
  forEachSample(mask, ox, oy, [&](int bit, int x, int y) {
    uint8_t* p = s.row(y) + x * fi.bytes_per_pixel;
    uint8_t src[4], dst[4] = {0, 0, 0, 255};
    for (int c = 0; c < 4; ++c) src[c] = static_cast<uint8_t>(unormFromFloat(color[bit][c], 8, rnd));
    for (int c = 0; c < fi.channels; ++c) dst[c] = p[c];
    for (int c = 0; c < fi.channels; ++c) {
      if (!(t.write_mask & (1u << c))) continue;
      const bool alpha = c == 3;
      const uint8_t sf = blendFactor8(alpha ? b.src_alpha : b.src_color, c, src, dst, k);
      const uint8_t df = blendFactor8(alpha ? b.dst_alpha : b.dst_color, c, src, dst, k);
      p[c] = blendEquation8(alpha ? b.alpha_op : b.color_op, src[c], sf, dst[c], df);
    }
  });
}

void integerBlock(const TargetContext& t, ColorFormat f, int ox, int oy, uint64_t mask, const glm::ivec4* icolor) {
  const FormatInfo fi = formatInfo(f);
  const BlendState& b = t.blend;
  if (!(t.write_mask & 1u)) return;  // one channel
  ColorSurface& s = *t.surface;
  forEachSample(mask, ox, oy, [&](int bit, int x, int y) {
    uint8_t* p = s.row(y) + x * fi.bytes_per_pixel;
    int64_t v = icolor[bit].x;
    if (b.enable) {
      v = blendInteger(b.color_op, v, b.src_color == BlendFactor::One, decodeInteger(f, p, 0),
                       b.dst_color == BlendFactor::One);
    }
    encodeInteger(f, p, v, t.model.integer_overflow);
  });
}

}  // namespace

void writeTargetBlock(const TargetContext& t, int ox, int oy, uint64_t mask, const glm::vec4* color,
                      const glm::ivec4* icolor) {
  if (t.surface == nullptr || t.write_mask == 0 || mask == 0) return;
  const ColorFormat f = t.surface->format();
  switch (formatInfo(f).kind) {
    case ChannelKind::Unorm:
      if (formatInfo(f).bits == 8 && t.blend.enable && t.model.unorm8_blend == Unorm8Blend::Integer) {
        unorm8IntegerBlock(t, f, ox, oy, mask, color);
      } else {
        floatBlock(t, f, ox, oy, mask, color);
      }
      break;
    case ChannelKind::Half:
    case ChannelKind::Float: floatBlock(t, f, ox, oy, mask, color); break;
    case ChannelKind::Sint:
    case ChannelKind::Uint: integerBlock(t, f, ox, oy, mask, icolor); break;
  }
}

}  // namespace raster
