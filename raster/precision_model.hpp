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

enum class UnormRounding : uint8_t { AddHalfTruncate, NearestEven };
enum class HalfRounding : uint8_t { NearestEven, TowardZeroSaturate };
enum class Denormals : uint8_t { Keep, FlushToZero };
enum class Unorm8Blend : uint8_t { Float, Integer };  // Integer: llvmpipe's lp_build_mul_norm
enum class IntegerOverflow : uint8_t { Saturate, Wrap };
// How half and float targets blend: Products, the equation as written (two
// products, each rounded, then the op); Gallivm, llvmpipe's simplified forms
// (complementary factors as a fused lerp, equal factors factored out, ZERO
// and ONE factors never multiplied; blend.hpp's blendGallivm).
enum class FloatBlend : uint8_t { Products, Gallivm };

struct PrecisionModel {
  UnormRounding unorm_rounding = UnormRounding::NearestEven;
  HalfRounding half_rounding = HalfRounding::NearestEven;
  Denormals denormals = Denormals::Keep;
  Unorm8Blend unorm8_blend = Unorm8Blend::Float;
  IntegerOverflow integer_overflow = IntegerOverflow::Saturate;
  FloatBlend float_blend = FloatBlend::Products;
  uint8_t subtexel_bits = 8;  // 0..12: the bilinear weights stay exact in float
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
