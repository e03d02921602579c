// Blend state and the scalar blend arithmetic per channel kind
// (docs/precision.md, "Blending"). blend_target.cpp applies it to a block of
// fragments; these functions are also the reference its tests compare with.
#pragma once

#include <cmath>
#include <cstdint>
#include <glm/vec4.hpp>

#include "raster/convert.hpp"

namespace raster {

enum class BlendOp : uint8_t { Add, Subtract, ReverseSubtract, Min, Max };

enum class BlendFactor : uint8_t {
  Zero,
  One,
  SrcColor,
  OneMinusSrcColor,
  DstColor,
  OneMinusDstColor,
  SrcAlpha,
  OneMinusSrcAlpha,
  DstAlpha,
  OneMinusDstAlpha,
  ConstantColor,
  OneMinusConstantColor,
};

struct BlendState {
  bool enable = false;
  BlendOp color_op = BlendOp::Add, alpha_op = BlendOp::Add;
  BlendFactor src_color = BlendFactor::One, dst_color = BlendFactor::Zero;
  BlendFactor src_alpha = BlendFactor::One, dst_alpha = BlendFactor::Zero;
  bool operator==(const BlendState&) const = default;
  // ONE/ONE addition on every channel: the counting and accumulation blend.
  static constexpr BlendState additive() {
    return {true,
            BlendOp::Add,
            BlendOp::Add,
            BlendFactor::One,
            BlendFactor::One,
            BlendFactor::One,
            BlendFactor::One};
  }
};

// Factor for channel c (0..3) from the source, destination and constant
// colours; channel 3 uses the alpha factor, the others the colour factor.
// Integer targets blend with the factors One and Zero only (the draw refuses others).
inline bool integerBlendSupported(const BlendState& b) {
  auto oneOrZero = [](BlendFactor f) { return f == BlendFactor::One || f == BlendFactor::Zero; };
  return !b.enable || (oneOrZero(b.src_color) && oneOrZero(b.dst_color));
}

inline float blendFactor(BlendFactor f, int c, const glm::vec4& s, const glm::vec4& d,
                         const glm::vec4& k) {
  switch (f) {
    case BlendFactor::Zero:
      return 0.0f;
    case BlendFactor::One:
      return 1.0f;
    case BlendFactor::SrcColor:
      return s[c];
    case BlendFactor::OneMinusSrcColor:
      return 1.0f - s[c];
    case BlendFactor::DstColor:
      return d[c];
    case BlendFactor::OneMinusDstColor:
      return 1.0f - d[c];
    case BlendFactor::SrcAlpha:
      return s[3];
    case BlendFactor::OneMinusSrcAlpha:
      return 1.0f - s[3];
    case BlendFactor::DstAlpha:
      return d[3];
    case BlendFactor::OneMinusDstAlpha:
      return 1.0f - d[3];
    case BlendFactor::ConstantColor:
      return k[c];
    case BlendFactor::OneMinusConstantColor:
      return 1.0f - k[c];
  }
  return 0.0f;
}

// The equation in float: each product rounded (and flushed if the model
// flushes denormals), then the sum or difference, rounded (no FMA). Min and
// Max ignore the factors (GL, D3D): Min is (s < d ? s : d), Max is
// (s > d ? s : d), so when either is NaN the result is d.
inline float blendEquation(BlendOp op, float s, float sf, float d, float df, Denormals den) {
  const float a = applyDenormals(s * sf, den), b = applyDenormals(d * df, den);
  switch (op) {
    case BlendOp::Add:
      return applyDenormals(a + b, den);
    case BlendOp::Subtract:
      return applyDenormals(a - b, den);
    case BlendOp::ReverseSubtract:
      return applyDenormals(b - a, den);
    case BlendOp::Min:
      return s < d ? s : d;
    case BlendOp::Max:
      return s > d ? s : d;
  }
  return 0.0f;
}

// llvmpipe's float blend (Mesa 22.3.6, gallivm lp_build_blend and
// lp_build_blend_soa, as the cross-check measures it; every operation's
// inputs and result flushed under DAZ/FTZ when the model flushes). Per
// channel, with the factors Fs, Fd and their values sf, df:
//  - equal factors with ADD, SUBTRACT, REVERSE_SUBTRACT: (s op d) times the
//    factor, one product instead of two;
//  - otherwise s Fs op d Fd;
// where a ZERO factor is the constant +0 and no multiplication, a ONE factor
// the value itself, and an added (or subtracted) constant +0 is no
// operation: ZERO/ZERO is +0 whatever s and d, ZERO/SRC_COLOR keeps the sign
// of d sc = -0. MIN and MAX have ONE factors (Mesa's state tracker forces
// them): min and max of the values. Newer gallivm also turns complementary
// factors (X/ONE_MINUS_X) into a lerp; this llvmpipe keeps the two products
// there (FloatBlend.EveryModeEqualsLlvmpipeUnderItsModel).
// A value of the JIT code: a float, or the compile-time constant +0 or 1
// that lp_build_mul and lp_build_add fold away.
struct GallivmValue {
  enum Kind : uint8_t { Value, Zero, One } kind = Value;
  float v = 0.0f;
  float value() const { return kind == Zero ? 0.0f : kind == One ? 1.0f : v; }
};

// Gallivm's factor pairs: X and ONE_MINUS_X (and ONE, ZERO) are
// complementary; ZERO and the ONE_MINUS forms are the inverse ones
// (PIPE_BLENDFACTOR_INV_*, numbered above the others).
inline bool complementaryFactors(BlendFactor a, BlendFactor b) {
  return a != b && static_cast<int>(a) / 2 == static_cast<int>(b) / 2;
}
inline bool inverseFactor(BlendFactor f) {
  return f == BlendFactor::Zero || (static_cast<int>(f) >= 3 && static_cast<int>(f) % 2 == 1);
}

// One-channel targets (R32F; lp_build_blend_aos's nr_channels == 1) also
// take gallivm's complementary-factor forms, F the non-inverse factor's
// value: ADD as a lerp fma(F, s - d, d) when the source's factor is F, fma(F,
// d - s, s) when the destination's is; SUBTRACT as (s + d) F - d or
// s - (s + d) F; REVERSE_SUBTRACT as d - (s + d) F or (s + d) F - s.
inline float blendComplementary(BlendOp op, bool source_is_f, float f, float s, float d,
                                Denormals den) {
  auto fl = [den](float x) { return applyDenormals(x, den); };
  const float F = fl(f), S = fl(s), D = fl(d);
  if (op == BlendOp::Add)
    return source_is_f ? fl(std::fma(F, fl(S - D), D)) : fl(std::fma(F, fl(D - S), S));
  const float t = fl(fl(S + D) * F);
  if (op == BlendOp::Subtract) return source_is_f ? fl(t - D) : fl(S - t);
  return source_is_f ? fl(D - t) : fl(t - S);
}

inline float blendGallivm(BlendOp op, BlendFactor fs, BlendFactor fd, float s, float sf, float d,
                          float df, Denormals den, bool one_channel = false) {
  auto fl = [den](float x) { return applyDenormals(x, den); };
  auto factor = [](BlendFactor f, float v) {
    if (f == BlendFactor::Zero) return GallivmValue{GallivmValue::Zero};
    if (f == BlendFactor::One) return GallivmValue{GallivmValue::One};
    return GallivmValue{GallivmValue::Value, v};
  };
  auto mul = [&](GallivmValue a, GallivmValue b) {
    if (a.kind == GallivmValue::Zero || b.kind == GallivmValue::Zero)
      return GallivmValue{GallivmValue::Zero};
    if (a.kind == GallivmValue::One) return b;
    if (b.kind == GallivmValue::One) return a;
    return GallivmValue{GallivmValue::Value, fl(fl(a.v) * fl(b.v))};
  };
  auto add = [&](GallivmValue a, GallivmValue b) {
    if (a.kind == GallivmValue::Zero) return b;
    if (b.kind == GallivmValue::Zero) return a;
    return GallivmValue{GallivmValue::Value, fl(fl(a.value()) + fl(b.value()))};
  };
  auto subtract = [&](GallivmValue a, GallivmValue b) {
    if (b.kind == GallivmValue::Zero) return a;
    return GallivmValue{GallivmValue::Value, fl(fl(a.value()) - fl(b.value()))};
  };
  const GallivmValue S{GallivmValue::Value, s}, D{GallivmValue::Value, d};
  const GallivmValue Fs = factor(fs, sf), Fd = factor(fd, df);
  if (op == BlendOp::Min || op == BlendOp::Max) {
    const float a = fl(s), b = fl(d);
    return op == BlendOp::Min ? (a < b ? a : b) : (a > b ? a : b);
  }
  if (one_channel && complementaryFactors(fs, fd)) {
    const bool source_is_f = !inverseFactor(fs);
    return blendComplementary(op, source_is_f, source_is_f ? sf : df, s, d, den);
  }
  if (fs == fd) {
    const GallivmValue r = op == BlendOp::Add        ? add(S, D)
                           : op == BlendOp::Subtract ? subtract(S, D)
                                                     : subtract(D, S);
    return mul(r, Fs).value();
  }
  const GallivmValue ts = mul(S, Fs);
  const GallivmValue td = mul(D, Fd);
  const GallivmValue r = op == BlendOp::Add        ? add(ts, td)
                         : op == BlendOp::Subtract ? subtract(ts, td)
                                                   : subtract(td, ts);
  return r.value();
}

// llvmpipe's 8-bit normalized multiply (gallivm lp_build_mul_norm):
// ab = a b; ab += ab >> 8; ab += 128; ab >>= 8. It differs from
// round(a b / 255) for 24 of the 65,536 pairs.
inline uint8_t mulNorm8(uint8_t a, uint8_t b) {
  uint32_t ab = uint32_t{a} * b;
  ab += ab >> 8;
  ab += 128;
  return static_cast<uint8_t>(ab >> 8);
}

inline uint8_t blendFactor8(BlendFactor f, int c, const uint8_t* s, const uint8_t* d,
                            const uint8_t* k) {
  switch (f) {
    case BlendFactor::Zero:
      return 0;
    case BlendFactor::One:
      return 255;
    case BlendFactor::SrcColor:
      return s[c];
    case BlendFactor::OneMinusSrcColor:
      return static_cast<uint8_t>(255 - s[c]);
    case BlendFactor::DstColor:
      return d[c];
    case BlendFactor::OneMinusDstColor:
      return static_cast<uint8_t>(255 - d[c]);
    case BlendFactor::SrcAlpha:
      return s[3];
    case BlendFactor::OneMinusSrcAlpha:
      return static_cast<uint8_t>(255 - s[3]);
    case BlendFactor::DstAlpha:
      return d[3];
    case BlendFactor::OneMinusDstAlpha:
      return static_cast<uint8_t>(255 - d[3]);
    case BlendFactor::ConstantColor:
      return k[c];
    case BlendFactor::OneMinusConstantColor:
      return static_cast<uint8_t>(255 - k[c]);
  }
  return 0;
}

// The 8-bit integer equation: two separately rounded products, then a
// saturating sum or difference; Min/Max on the bytes.
inline uint8_t blendEquation8(BlendOp op, uint8_t s, uint8_t sf, uint8_t d, uint8_t df) {
  const int a = mulNorm8(s, sf), b = mulNorm8(d, df);
  switch (op) {
    case BlendOp::Add:
      return static_cast<uint8_t>(a + b > 255 ? 255 : a + b);
    case BlendOp::Subtract:
      return static_cast<uint8_t>(a - b < 0 ? 0 : a - b);
    case BlendOp::ReverseSubtract:
      return static_cast<uint8_t>(b - a < 0 ? 0 : b - a);
    case BlendOp::Min:
      return s < d ? s : d;
    case BlendOp::Max:
      return s > d ? s : d;
  }
  return 0;
}

// Integer targets: the equation on the integers with factors One or Zero
// (checked at the draw), then saturate to [lo, hi] or wrap modulo 2^bits.
inline int64_t blendInteger(BlendOp op, int64_t s, bool s_one, int64_t d, bool d_one) {
  const int64_t a = s_one ? s : 0, b = d_one ? d : 0;
  switch (op) {
    case BlendOp::Add:
      return a + b;
    case BlendOp::Subtract:
      return a - b;
    case BlendOp::ReverseSubtract:
      return b - a;
    case BlendOp::Min:
      return s < d ? s : d;
    case BlendOp::Max:
      return s > d ? s : d;
  }
  return 0;
}

}  // namespace raster
