#include "raster/blend_target.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#include "raster/simd.hpp"
#include "raster/surface.hpp"
#include "raster/texel.hpp"

namespace raster {
namespace {

float clamp01(float v) {
  return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
}  // NaN -> 0

template <class Fn>
void forEachSample(uint64_t mask, int ox, int oy, Fn&& fn) {
  while (mask != 0) {
    const int bit = std::countr_zero(mask);
    mask &= mask - 1;
    fn(bit, ox + (bit & 7), oy + (bit >> 3));
  }
}

// A target without alpha under gallivm: DST_ALPHA is the constant ONE and
// ONE_MINUS_DST_ALPHA the constant ZERO (llvmpipe's make_variant_key,
// force_dst_alpha_one), so they fold as ONE and ZERO do.
BlendState withoutDestinationAlpha(BlendState b) {
  for (BlendFactor* f : {&b.src_color, &b.dst_color, &b.src_alpha, &b.dst_alpha}) {
    if (*f == BlendFactor::DstAlpha) *f = BlendFactor::One;
    if (*f == BlendFactor::OneMinusDstAlpha) *f = BlendFactor::Zero;
  }
  return b;
}

// Float-evaluated blending for UNORM, half and float formats.
void floatBlock(const TargetContext& t, ColorFormat f, int ox, int oy, uint64_t mask,
                const glm::vec4* color) {
  const FormatInfo fi = formatInfo(f);
  const bool unorm = fi.kind == ChannelKind::Unorm;
  // Half targets may blend with float32 denormals kept (llvmpipe does).
  const Denormals den =
      fi.kind == ChannelKind::Half ? t.model.half_target_denormals : t.model.denormals;
  const bool gallivm = !unorm && t.model.float_blend == FloatBlend::Gallivm;
  const BlendState b = gallivm && fi.channels < 4 ? withoutDestinationAlpha(t.blend) : t.blend;
  const bool one_channel = gallivm && fi.channels == 1;
  glm::vec4 k = t.constant;
  if (unorm) k = glm::vec4(clamp01(k.r), clamp01(k.g), clamp01(k.b), clamp01(k.a));
  ColorSurface& s = *t.surface;
  forEachSample(mask, ox, oy, [&](int bit, int x, int y) {
    uint8_t* p = s.row(y) + x * fi.bytes_per_pixel;
    glm::vec4 src = color[bit];
    if (unorm) {
      for (int c = 0; c < 4; ++c)
        src[c] = clamp01(src[c]);
    }
    glm::vec4 r = src;  // a plain write moves the bits (denormals too)
    if (b.enable) {
      glm::vec4 dst = decodeTexel(f, p);
      // The equation's inputs flushed (DAZ); gallivm's own operations flush
      // theirs, and a term it never computes moves its value as it is.
      if (!unorm && !gallivm) {
        for (int c = 0; c < 4; ++c) {
          src[c] = applyDenormals(src[c], den);
          dst[c] = applyDenormals(dst[c], den);
        }
      }
      for (int c = 0; c < 4; ++c) {
        const bool alpha = c == 3;
        float sf = blendFactor(alpha ? b.src_alpha : b.src_color, c, src, dst, k);
        float df = blendFactor(alpha ? b.dst_alpha : b.dst_color, c, src, dst, k);
        if (unorm) sf = clamp01(sf), df = clamp01(df);
        const BlendOp op = alpha ? b.alpha_op : b.color_op;
        if (gallivm) {
          r[c] =
              blendGallivm(op, alpha ? b.src_alpha : b.src_color, alpha ? b.dst_alpha : b.dst_color,
                           src[c], sf, dst[c], df, den, one_channel);
        } else {
          r[c] = blendEquation(op, src[c], sf, dst[c], df, den);
        }
        if (unorm) r[c] = clamp01(r[c]);
      }
    }
    for (int c = 0; c < fi.channels; ++c) {
      if (t.write_mask & (1u << c)) encodeChannel(f, p, c, r[c], t.model);
    }
  });
}

// llvmpipe's 8-bit lerp (lp_build_lerp on normalized bytes, weights not
// prescaled: x + (x >> 7) in [0, 256], then pmulhrsw's rounding):
// v0 + ((x' (v1 - v0) + 128) >> 8), the shift flooring.
uint8_t lerpNorm8(int x, int v0, int v1) {
  const int xs = x + (x >> 7);
  return static_cast<uint8_t>(v0 + ((xs * (v1 - v0) + 128) >> 8));
}

// UNORM8 blending in 8-bit integers (the llvmpipe model).
void unorm8IntegerBlock(const TargetContext& t, ColorFormat f, int ox, int oy, uint64_t mask,
                        const glm::vec4* color) {
  const FormatInfo fi = formatInfo(f);
  const BlendState b = fi.channels < 4 ? withoutDestinationAlpha(t.blend) : t.blend;
  // One channel: a complementary pair with ADD is a lerp (lp_build_blend).
  const bool lerp = fi.channels == 1 && b.color_op == BlendOp::Add &&
                    complementaryFactors(b.src_color, b.dst_color);
  const UnormRounding rnd = t.model.unorm_rounding;
  uint8_t k[4];
  for (int c = 0; c < 4; ++c)
    k[c] = static_cast<uint8_t>(unormFromFloat(t.constant[c], 8, rnd));
  ColorSurface& s = *t.surface;
  forEachSample(mask, ox, oy, [&](int bit, int x, int y) {
    uint8_t* p = s.row(y) + x * fi.bytes_per_pixel;
    uint8_t src[4], dst[4] = {0, 0, 0, 255};
    for (int c = 0; c < 4; ++c)
      src[c] = static_cast<uint8_t>(unormFromFloat(color[bit][c], 8, rnd));
    for (int c = 0; c < fi.channels; ++c)
      dst[c] = p[c];
    for (int c = 0; c < fi.channels; ++c) {
      if (!(t.write_mask & (1u << c))) continue;
      const bool alpha = c == 3;
      const uint8_t sf = blendFactor8(alpha ? b.src_alpha : b.src_color, c, src, dst, k);
      const uint8_t df = blendFactor8(alpha ? b.dst_alpha : b.dst_color, c, src, dst, k);
      if (lerp) {
        p[c] = !inverseFactor(b.src_color) ? lerpNorm8(sf, dst[c], src[c])
                                           : lerpNorm8(df, src[c], dst[c]);
        continue;
      }
      p[c] = blendEquation8(alpha ? b.alpha_op : b.color_op, src[c], sf, dst[c], df);
    }
  });
}

// llvmpipe's normalized 16-bit multiply (lp_build_mul_norm, n = 16).
uint32_t mulNorm16(uint32_t a, uint32_t b) {
  uint32_t ab = a * b;
  ab += ab >> 16;
  return (ab + 0x8000u) >> 16;
}

// llvmpipe's 16-bit lerp (lp_build_lerp_simple, wide normalized weights):
// v0 + ((x + (x >> 15)) (v1 - v0) >> 16) in 32-bit wrapping arithmetic.
uint32_t lerpNorm16(uint32_t x, uint32_t v0, uint32_t v1) {
  const uint32_t delta = v1 - v0;
  return (v0 + (((x + (x >> 15)) * delta) >> 16)) & 0xffffu;
}

// 16-bit UNORM blending in 16-bit integers (the llvmpipe model): the source
// and constant converted by the model's rounding, ONE_MINUS as the bitwise
// complement, products by mulNorm16, saturating sums; one channel, so a
// complementary pair with ADD is a lerp (lp_build_blend); MIN and MAX of
// the values.
void unorm16IntegerBlock(const TargetContext& t, ColorFormat f, int ox, int oy, uint64_t mask,
                         const glm::vec4* color) {
  if (!(t.write_mask & 1u)) return;  // one channel
  const BlendState b = withoutDestinationAlpha(t.blend);
  const UnormRounding rnd = t.model.unorm_rounding;
  const uint32_t k = unormFromFloat(t.constant[0], 16, rnd);
  ColorSurface& surface = *t.surface;
  const int bytes = formatInfo(f).bytes_per_pixel;
  forEachSample(mask, ox, oy, [&](int bit, int x, int y) {
    uint8_t* p = surface.row(y) + x * bytes;
    uint16_t stored;
    std::memcpy(&stored, p, 2);
    const uint32_t s = unormFromFloat(color[bit][0], 16, rnd), d = stored;
    const uint32_t sa = unormFromFloat(color[bit][3], 16, rnd);
    auto value = [&](BlendFactor factor) -> uint32_t {
      switch (factor) {
        case BlendFactor::Zero:
          return 0u;
        case BlendFactor::SrcColor:
          return s;
        case BlendFactor::OneMinusSrcColor:
          return ~s & 0xffffu;
        case BlendFactor::DstColor:
          return d;
        case BlendFactor::OneMinusDstColor:
          return ~d & 0xffffu;
        case BlendFactor::SrcAlpha:
          return sa;
        case BlendFactor::OneMinusSrcAlpha:
          return ~sa & 0xffffu;
        case BlendFactor::ConstantColor:
          return k;
        case BlendFactor::OneMinusConstantColor:
          return ~k & 0xffffu;
        default:  // One (destination alpha is ONE or ZERO already)
          return 0xffffu;
      }
    };
    auto term = [&](uint32_t v, BlendFactor factor) {
      if (factor == BlendFactor::Zero) return 0u;
      if (factor == BlendFactor::One) return v;
      return mulNorm16(v, value(factor));
    };
    uint32_t r;
    const BlendOp op = b.color_op;
    if (op == BlendOp::Min || op == BlendOp::Max) {
      r = op == BlendOp::Min ? std::min(s, d) : std::max(s, d);
    } else if (op == BlendOp::Add && complementaryFactors(b.src_color, b.dst_color)) {
      r = !inverseFactor(b.src_color) ? lerpNorm16(value(b.src_color), d, s)
                                      : lerpNorm16(value(b.dst_color), s, d);
    } else {
      const uint32_t ts = term(s, b.src_color), td = term(d, b.dst_color);
      r = op == BlendOp::Add        ? std::min(ts + td, 0xffffu)
          : op == BlendOp::Subtract ? (ts > td ? ts - td : 0u)
                                    : (td > ts ? td - ts : 0u);
    }
    const auto out = static_cast<uint16_t>(r);
    std::memcpy(p, &out, 2);
  });
}

void integerBlock(const TargetContext& t, ColorFormat f, int ox, int oy, uint64_t mask,
                  const glm::ivec4* icolor) {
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

// --- Fast kernels for the two commonest merges: plain writes and ONE/ONE
// additive blending (counting). Each computes exactly what the general path
// above computes for that state (Blend.EveryFactorPerFormatClassMatchesTheScalarReference
// runs both), without deciding per channel what to do.

bool isAdditive(const BlendState& b) {
  return b == BlendState::additive();
}

// float32 formats: Add ONE/ONE is fl(s + d) on the (flushed) inputs,
// flushed; a plain write moves the bits as they are.
template <int C, bool kFlush>
void float32Kernel(const TargetContext& t, int ox, int oy, uint64_t mask, const glm::vec4* color,
                   bool additive) {
  ColorSurface& s = *t.surface;
  auto den = [](float v) { return kFlush ? applyDenormals(v, Denormals::FlushToZero) : v; };
  for (int j = 0; j < 8; ++j) {
    const unsigned row = static_cast<unsigned>(mask >> (8 * j)) & 0xffu;
    if (row == 0) continue;
    float* p = reinterpret_cast<float*>(s.row(oy + j)) + static_cast<size_t>(ox) * C;
    const glm::vec4* src = color + 8 * j;
    if (row == 0xffu && ox + 8 <= s.width()) {  // a full row: straight, vectorizable loop
      for (int i = 0; i < 8; ++i) {
        for (int c = 0; c < C; ++c) {
          p[i * C + c] = additive ? den(den(src[i][c]) + den(p[i * C + c])) : src[i][c];
        }
      }
      continue;
    }
    for (int i = 0; i < 8; ++i) {
      if (!(row & (1u << i))) continue;
      for (int c = 0; c < C; ++c) {
        p[i * C + c] = additive ? den(den(src[i][c]) + den(p[i * C + c])) : src[i][c];
      }
    }
  }
}

// RGBA8: the source converted once per sample; Add ONE/ONE in float is
// clamp(s + k/255) then the model's rounding; in 8-bit integers (llvmpipe)
// mul_norm(x, 255) = x, so it is the saturating byte sum.
// unormFromFloat(v, 8, rnd) for four channels already clamped to [0, 1]:
// AddHalfTruncate in float as the scalar rule; NearestEven by adding and
// subtracting 2^52, which rounds a double in [0, 255] to the nearest integer,
// ties to even, exactly; Gallivm the same with 2^23 on the float
// product.
simd::u4 unorm8FromClamped(simd::f4 v, UnormRounding rnd) {
  using namespace simd;
  if (rnd == UnormRounding::AddHalfTruncate) {
    return reinterpret_cast<u4>(__builtin_convertvector(v * 255.0f + 0.5f, i4));
  }
  if (rnd == UnormRounding::Gallivm) {  // 2^23 added rounds a float in [0, 255]
    return reinterpret_cast<u4>(__builtin_convertvector((v * 255.0f + 0x1p23f) - 0x1p23f, i4));
  }
  const d4 x = __builtin_convertvector(v, d4) * 255.0;
  return reinterpret_cast<u4>(__builtin_convertvector((x + 0x1p52) - 0x1p52, i4));
}

// rne(fl(255 v)) of the 32 channels of a full RGBA8 row, v = clamp01 of each
// of `src`'s eight sources, in q (row byte order, four f8 lanes); false when
// some channel's fl(255 v) lies farther than 1/2 - 2^-12 from its integer,
// nearer a tie than docs/precision.md 11's byte forms allow.
bool roundRowClearOfTies(const glm::vec4* src, simd::i8 (&q)[4]) {
  using namespace simd;
  static_assert(sizeof(glm::vec4) == 4 * sizeof(float));
  const f8 zero = splat<f8>(0.0f), one = splat<f8>(1.0f);
  const f8 margin = splat<f8>(0.5f - 0x1p-12f);
  const auto* bytes = reinterpret_cast<const unsigned char*>(src);
  i8 near_tie{};
  for (int k = 0; k < 4; ++k) {
    const f8 x = minOf(maxOf(load<f8>(bytes + 32 * k), zero), one) * 255.0f;  // NaN -> 0
    const f8 r = (x + 0x1p23f) - 0x1p23f;  // rne, for x in [0, 255]
    const f8 d = x - r;                    // exact
    near_tie |= (d > margin) | (-d > margin);
    q[k] = __builtin_convertvector(r, i8);
  }
  return signBits(near_tie) == 0;
}

void rgba8Kernel(const TargetContext& t, int ox, int oy, uint64_t mask, const glm::vec4* color,
                 bool additive) {
  using namespace simd;
  // floatFromUnorm(k, 8) for every byte, computed once (the same divisions).
  static const auto kToFloat = [] {
    std::array<float, 256> table{};
    for (uint32_t k = 0; k < 256; ++k)
      table[k] = floatFromUnorm(k, 8);
    return table;
  }();
  ColorSurface& s = *t.surface;
  const UnormRounding rnd = t.model.unorm_rounding;
  const bool integer = t.model.unorm8_blend == Unorm8Blend::Integer;
  const f4 zero = splat<f4>(0.0f), one = splat<f4>(1.0f);
  auto one_sample = [&](const glm::vec4& color_in, uint8_t* p) {
    const f4 src = minOf(maxOf(load<f4>(&color_in[0]), zero), one);  // NaN -> 0, as clamp01
    u4 r;
    if (!additive) {
      r = unorm8FromClamped(src, rnd);
    } else if (integer) {
      const u4 d = __builtin_convertvector(load<b4>(p), u4);
      r = minOf(unorm8FromClamped(src, rnd) + d, splat<u4>(255u));
    } else {
      const f4 d = {kToFloat[p[0]], kToFloat[p[1]], kToFloat[p[2]], kToFloat[p[3]]};
      r = unorm8FromClamped(minOf(maxOf(src + d, zero), one), rnd);
    }
    store(p, __builtin_convertvector(r, b4));
  };
  for (int j = 0; j < 8; ++j) {
    const unsigned row = static_cast<unsigned>(mask >> (8 * j)) & 0xffu;
    if (row == 0) continue;
    uint8_t* p = s.row(oy + j) + 4 * ox;
    const glm::vec4* src = color + 8 * j;
    if (row != 0xffu) {
      for (int i = 0; i < 8; ++i) {
        if (row & (1u << i)) one_sample(src[i], p + 4 * i);
      }
      continue;
    }
    // ONE/ONE under the float evaluation adds bytes, and a plain NearestEven
    // write stores them, where no channel is near a tie (precision.md 11,
    // "Additive RGBA8 as bytes" and "Plain RGBA8 writes in float").
    if ((additive && !integer) || (!additive && rnd == UnormRounding::NearestEven)) {
      i8 q[4];
      if (roundRowClearOfTies(src, q)) {
        if (additive) {
          addBytesSaturated(q, p);
        } else {
          storeBytes(q, p);
        }
        continue;
      }
    }
    // A full row: 32 channels as plain loops the compiler vectorizes; the
    // same operations as one_sample, lane by lane.
    float v[32];
    for (int i = 0; i < 8; ++i)
      for (int c = 0; c < 4; ++c)
        v[4 * i + c] = src[i][c];
    for (float& x : v)
      x = x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
    int32_t q[32];
    if (additive && !integer) {
      for (int k = 0; k < 32; ++k) {
        const float x = v[k] + kToFloat[p[k]];
        v[k] = x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
      }
    }
    if (rnd == UnormRounding::AddHalfTruncate) {
      for (int k = 0; k < 32; ++k) {
        // NOLINTNEXTLINE(bugprone-incorrect-roundings): "+0.5 and truncate" is the rule itself
        q[k] = static_cast<int32_t>(v[k] * 255.0f + 0.5f);
      }
    } else if (rnd == UnormRounding::Gallivm) {
      for (int k = 0; k < 32; ++k)
        q[k] = static_cast<int32_t>((v[k] * 255.0f + 0x1p23f) - 0x1p23f);
    } else {
      for (int k = 0; k < 32; ++k) {
        q[k] = static_cast<int32_t>((static_cast<double>(v[k]) * 255.0 + 0x1p52) - 0x1p52);
      }
    }
    if (additive && integer) {
      for (int k = 0; k < 32; ++k)
        q[k] = std::min(q[k] + static_cast<int32_t>(p[k]), 255);
    }
    for (int k = 0; k < 32; ++k)
      p[k] = static_cast<uint8_t>(q[k]);
  }
}

// RGBA16F written without blending: each channel's halfFromFloat under the
// model's rounding, as encodeChannel, without its per-channel format lookup
// (ssv03's receiver positions, the rgba16f options of ssoc07 and flood04).
void rgba16fWriteKernel(const TargetContext& t, int ox, int oy, uint64_t mask,
                        const glm::vec4* color) {
  ColorSurface& s = *t.surface;
  const HalfRounding rounding = t.model.half_rounding;
  forEachSample(mask, ox, oy, [&](int bit, int x, int y) {
    const std::array<uint16_t, 4> h = {
        halfFromFloat(color[bit].r, rounding), halfFromFloat(color[bit].g, rounding),
        halfFromFloat(color[bit].b, rounding), halfFromFloat(color[bit].a, rounding)};
    std::memcpy(s.row(y) + 8 * static_cast<size_t>(x), h.data(), 8);
  });
}

}  // namespace

void writeTargetBlock(const TargetContext& t, int ox, int oy, uint64_t mask, const glm::vec4* color,
                      const glm::ivec4* icolor) {
  if (t.surface == nullptr || t.write_mask == 0 || mask == 0) return;
  const ColorFormat f = t.surface->format();
  const bool additive = isAdditive(t.blend);
  if ((additive || !t.blend.enable) && t.write_mask == 0xf) {
    const bool flush = t.model.denormals == Denormals::FlushToZero;
    switch (f) {
      case ColorFormat::RGBA32F:
        (flush ? float32Kernel<4, true> : float32Kernel<4, false>)(t, ox, oy, mask, color,
                                                                   additive);
        return;
      case ColorFormat::R32F:
        (flush ? float32Kernel<1, true> : float32Kernel<1, false>)(t, ox, oy, mask, color,
                                                                   additive);
        return;
      case ColorFormat::RGBA8_UNORM:
        rgba8Kernel(t, ox, oy, mask, color, additive);
        return;
      case ColorFormat::RGBA16F:
        if (additive) break;
        rgba16fWriteKernel(t, ox, oy, mask, color);
        return;
      default:
        break;
    }
  }
  switch (formatInfo(f).kind) {
    case ChannelKind::Unorm:
      if (formatInfo(f).bits == 8 && t.blend.enable &&
          t.model.unorm8_blend == Unorm8Blend::Integer) {
        unorm8IntegerBlock(t, f, ox, oy, mask, color);
      } else if (formatInfo(f).bits == 16 && t.blend.enable &&
                 t.model.unorm16_blend == Unorm16Blend::Integer) {
        unorm16IntegerBlock(t, f, ox, oy, mask, color);
      } else {
        floatBlock(t, f, ox, oy, mask, color);
      }
      break;
    case ChannelKind::Half:
    case ChannelKind::Float:
      floatBlock(t, f, ox, oy, mask, color);
      break;
    case ChannelKind::Sint:
    case ChannelKind::Uint:
      integerBlock(t, f, ox, oy, mask, icolor);
      break;
  }
}

}  // namespace raster
