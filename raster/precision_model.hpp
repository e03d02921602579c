// The precision model: the choices the specs leave open and real GPUs make
// differently, made explicit, one per Device. A user re-runs the same passes
// under another model to see whether an artifact is the algorithm's or the
// arithmetic's. Presets: reference (the documented default), d3d11, llvmpipe
// (docs/precision.md, "Precision models").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "raster/error.hpp"

namespace raster {

// FLOAT -> UNORM (convert.hpp): AddHalfTruncate (D3D11), NearestEven of the
// exact product, or Gallivm, llvmpipe's lp_build_conv (8 bits: the product
// rounded to float, then to the nearest integer; 16 bits: its magic-number
// rule).
enum class UnormRounding : uint8_t { AddHalfTruncate, NearestEven, Gallivm };
// UNORM texel -> float when a texture is sampled: Divide, i / (2^n - 1)
// correctly rounded; TimesReciprocal, fl(i x fl(1 / (2^n - 1))) (llvmpipe's
// lp_build_unsigned_norm_to_float).
enum class UnormDecode : uint8_t { Divide, TimesReciprocal };
// Bilinear filtering of 8-bit UNORM textures (RGBA8, R8): Float, the decoded
// texels weighted in float as every other format is; FixedPoint8, in 8-bit
// integers as llvmpipe's AoS sampler does (8 sub-texel bits, each lerp
// a + ((w (b - a) + 128) >> 8), x then y), decoded after.
enum class Unorm8Filter : uint8_t { Float, FixedPoint8 };
// Bilinear filtering of the other formats (and of 8-bit ones under Float):
// WeightedSum, weights quantized to subtexel_bits and the weighted sum of
// four; FusedLerp, llvmpipe's SoA sampler: the unquantized weight frac(u),
// u = max(min(s W, W) - 1/2, 0), and lerps fma(w, b - a, a) along x, then y.
enum class FloatFilter : uint8_t { WeightedSum, FusedLerp };
enum class HalfRounding : uint8_t { NearestEven, TowardZeroSaturate };
enum class Denormals : uint8_t { Keep, FlushToZero };
enum class Unorm8Blend : uint8_t { Float, Integer };  // Integer: llvmpipe's lp_build_mul_norm
// How 16-bit UNORM targets (R16) blend: Float, the equation in float;
// Integer, llvmpipe's normalized 16-bit integers (blend_target.cpp).
enum class Unorm16Blend : uint8_t { Float, Integer };
enum class IntegerOverflow : uint8_t { Saturate, Wrap };
// How half and float targets blend: Products, the equation as written (two
// products, each rounded, then the op); Gallivm, llvmpipe's simplified forms
// (complementary factors as a fused lerp, equal factors factored out, ZERO
// and ONE factors never multiplied; blend.hpp's blendGallivm).
enum class FloatBlend : uint8_t { Products, Gallivm };

struct PrecisionModel {
  UnormRounding unorm_rounding = UnormRounding::NearestEven;
  HalfRounding half_rounding = HalfRounding::NearestEven;
  // float32 denormals in arithmetic (blend equations, filters): inputs and
  // results flushed, sign kept. Data movement (plain writes, clears, a
  // blend term never computed) keeps them under every model (D3D11 3.1.3).
  Denormals denormals = Denormals::Keep;
  // The same for the blend arithmetic of half targets (llvmpipe keeps float32
  // denormals there while flushing them for float32 targets).
  Denormals half_target_denormals = Denormals::Keep;
  Unorm8Blend unorm8_blend = Unorm8Blend::Float;
  Unorm16Blend unorm16_blend = Unorm16Blend::Float;
  IntegerOverflow integer_overflow = IntegerOverflow::Saturate;
  FloatBlend float_blend = FloatBlend::Products;
  UnormDecode unorm_decode = UnormDecode::Divide;
  Unorm8Filter unorm8_filter = Unorm8Filter::Float;
  FloatFilter float_filter = FloatFilter::WeightedSum;
  uint8_t subtexel_bits = 8;  // 0..12: WeightedSum's weights stay exact in float
  bool operator==(const PrecisionModel&) const = default;
};

PrecisionModel referenceModel();
PrecisionModel d3d11Model();
PrecisionModel llvmpipeModel();
// "reference", "d3d11" or "llvmpipe"; nullopt for any other name.
std::optional<PrecisionModel> presetModel(std::string_view name);
// The preset's name when the model equals one, else a field-by-field description.
std::string describe(const PrecisionModel& model);
// Throws InvalidArgument naming the first field out of range.
void validateModel(const PrecisionModel& model);

}  // namespace raster
