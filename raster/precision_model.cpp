#include "raster/precision_model.hpp"

#include "raster/error.hpp"

namespace raster {

PrecisionModel referenceModel() {
  return PrecisionModel{};
}

PrecisionModel d3d11Model() {
  PrecisionModel m;
  m.unorm_rounding = UnormRounding::AddHalfTruncate;  // D3D11 3.2.3.6
  m.half_rounding =
      HalfRounding::TowardZeroSaturate;  // D3D11 3.2.2 allows it; the hardware of the time did it
  m.denormals = Denormals::FlushToZero;  // D3D11 3.1.3, float blending included
  m.half_target_denormals = Denormals::FlushToZero;
  return m;
}

PrecisionModel llvmpipeModel() {
  PrecisionModel m;
  m.unorm_rounding = UnormRounding::Gallivm;           // lp_build_conv: minps, mulps, cvtps2dq
  m.unorm8_blend = Unorm8Blend::Integer;               // lp_build_mul_norm in 8-bit lanes
  m.unorm16_blend = Unorm16Blend::Integer;             // and in 16-bit lanes
  m.denormals = Denormals::FlushToZero;                // llvmpipe sets DAZ/FTZ in its JIT code
  m.half_target_denormals = Denormals::Keep;           // measured: half targets' blends keep them
  m.half_rounding = HalfRounding::TowardZeroSaturate;  // its float -> half conversion
  m.float_blend = FloatBlend::Gallivm;                 // lp_build_blend's simplified forms
  m.unorm_decode = UnormDecode::TimesReciprocal;       // lp_build_unsigned_norm_to_float
  m.unorm8_filter = Unorm8Filter::FixedPoint8;         // lp_bld_sample_aos.c, lp_build_lerp
  m.float_filter = FloatFilter::FusedLerp;             // lp_bld_sample_soa.c, llvm.fmuladd
  return m;
}

std::optional<PrecisionModel> presetModel(std::string_view name) {
  if (name == "reference") return referenceModel();
  if (name == "d3d11") return d3d11Model();
  if (name == "llvmpipe") return llvmpipeModel();
  return std::nullopt;
}

std::string describe(const PrecisionModel& m) {
  if (m == referenceModel()) return "reference";
  if (m == d3d11Model()) return "d3d11";
  if (m == llvmpipeModel()) return "llvmpipe";
  std::string s = "unorm_rounding=";
  s += m.unorm_rounding == UnormRounding::NearestEven
           ? "nearest_even"
           : (m.unorm_rounding == UnormRounding::Gallivm ? "gallivm" : "add_half_truncate");
  s += " half_rounding=";
  s += m.half_rounding == HalfRounding::NearestEven ? "nearest_even" : "toward_zero_saturate";
  s += " denormals=";
  s += m.denormals == Denormals::Keep ? "keep" : "flush";
  s += " half_target_denormals=";
  s += m.half_target_denormals == Denormals::Keep ? "keep" : "flush";
  s += " unorm8_blend=";
  s += m.unorm8_blend == Unorm8Blend::Float ? "float" : "integer";
  s += " unorm16_blend=";
  s += m.unorm16_blend == Unorm16Blend::Float ? "float" : "integer";
  s += " integer_overflow=";
  s += m.integer_overflow == IntegerOverflow::Saturate ? "saturate" : "wrap";
  s += " float_blend=";
  s += m.float_blend == FloatBlend::Products ? "products" : "gallivm";
  s += " unorm_decode=";
  s += m.unorm_decode == UnormDecode::Divide ? "divide" : "times_reciprocal";
  s += " unorm8_filter=";
  s += m.unorm8_filter == Unorm8Filter::Float ? "float" : "fixed_point8";
  s += " float_filter=";
  s += m.float_filter == FloatFilter::WeightedSum ? "weighted_sum" : "fused_lerp";
  s += " subtexel_bits=" + std::to_string(m.subtexel_bits);
  return s;
}

void validateModel(const PrecisionModel& m) {
  auto bad = [](const char* f) {
    throw InvalidArgument(std::string("precision model: ") + f + " out of range");
  };
  if (static_cast<unsigned>(m.unorm_rounding) > 2) bad("unorm_rounding");
  if (static_cast<unsigned>(m.unorm_decode) > 1) bad("unorm_decode");
  if (static_cast<unsigned>(m.unorm8_filter) > 1) bad("unorm8_filter");
  if (static_cast<unsigned>(m.float_filter) > 1) bad("float_filter");
  if (static_cast<unsigned>(m.half_rounding) > 1) bad("half_rounding");
  if (static_cast<unsigned>(m.denormals) > 1) bad("denormals");
  if (static_cast<unsigned>(m.half_target_denormals) > 1) bad("half_target_denormals");
  if (static_cast<unsigned>(m.unorm8_blend) > 1) bad("unorm8_blend");
  if (static_cast<unsigned>(m.unorm16_blend) > 1) bad("unorm16_blend");
  if (static_cast<unsigned>(m.float_blend) > 1) bad("float_blend");
  if (static_cast<unsigned>(m.integer_overflow) > 1) bad("integer_overflow");
  // Past 12 bits the bilinear weights' products no longer fit float's 24.
  if (m.subtexel_bits > 12) bad("subtexel_bits (0..12)");
}

}  // namespace raster
