// Format conversions by hand-computed values at their edges, and exhaustively
// where the domain is small (docs/precision.md, "Conversions").
#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "raster/convert.hpp"
#include "raster/precision_model.hpp"

namespace {

using raster::HalfRounding;
using raster::UnormRounding;

TEST(UnormConversion, SaturationAndNan) {
  for (UnormRounding r : {UnormRounding::AddHalfTruncate, UnormRounding::NearestEven}) {
    EXPECT_EQ(raster::unormFromFloat(-0.5f, 8, r), 0u);
    EXPECT_EQ(raster::unormFromFloat(-0.0f, 8, r), 0u);
    EXPECT_EQ(raster::unormFromFloat(std::nanf(""), 8, r), 0u);
    EXPECT_EQ(raster::unormFromFloat(1.0f, 8, r), 255u);
    EXPECT_EQ(raster::unormFromFloat(3.0f, 8, r), 255u);
    EXPECT_EQ(raster::unormFromFloat(INFINITY, 16, r), 65535u);
    // The one exact tie: 0.5 (2^n - 1) = 2^(n-1) - 1/2 goes to 2^(n-1) under both rules.
    EXPECT_EQ(raster::unormFromFloat(0.5f, 8, r), 128u);
    EXPECT_EQ(raster::unormFromFloat(0.5f, 16, r), 32768u);
  }
}

TEST(UnormConversion, FloatEvaluatedTruncationRoundsUpJustBelowHalf) {
  // v = fl(128.5 / 255) = 0.503921568...: v * 255 = 128.49999994 exactly, but
  // fl(v * 255) = 128.5 and + 0.5 = 129: the D3D rule gives 129, nearest 128.
  const float v = 128.5f / 255.0f;
  EXPECT_EQ(raster::unormFromFloat(v, 8, UnormRounding::AddHalfTruncate), 129u);
  EXPECT_EQ(raster::unormFromFloat(v, 8, UnormRounding::NearestEven), 128u);
  // v = 0.0019607842 (one ulp below fl(0.5 / 255)): v * 255 = 0.49999997,
  // + 0.5 = 0.99999997 rounds to 1.0 in float: D3D gives 1, nearest 0.
  const float w = std::nextafter(0.5f / 255.0f, 0.0f);
  EXPECT_EQ(raster::unormFromFloat(w, 8, UnormRounding::AddHalfTruncate), 1u);
  EXPECT_EQ(raster::unormFromFloat(w, 8, UnormRounding::NearestEven), 0u);
}

// llvmpipe's rule: the product rounded to float, then to the nearest
// integer, ties to even. fl(0.5 / 255) = 0x3b008081 times 255 is
// 0.50000001 exactly (nearest: 1) but 0.5 in float (a tie: 0); fl(2.5 / 255)
// = 0x3c20a0a1 is 2.50000004 (3) and 2.5 in float (2). fl(128.5 / 255) is
// 128.49999994 (128) and 128.5 in float (128: even both ways). Of the 255
// boundaries fl((k + 1/2) / 255), 127 become float ties that round the other
// way: 64 down to k (every even k below 128, the exact product above the
// tie) and 63 up to k + 1 (every odd k above 128, the exact product below it)
// (TextureCrossCheck.FloatToUnorm8WritesEqualLlvmpipeUnderItsPreset).
TEST(UnormConversion, FloatProductNearestEvenTakesTheFloatTie) {
  const UnormRounding f = UnormRounding::Gallivm, n = UnormRounding::NearestEven;
  const float half_code = std::bit_cast<float>(0x3b008081u);
  EXPECT_EQ(half_code, 0.5f / 255.0f);
  EXPECT_EQ(raster::unormFromFloat(half_code, 8, n), 1u);
  EXPECT_EQ(raster::unormFromFloat(half_code, 8, f), 0u);
  const float two_and_half = std::bit_cast<float>(0x3c20a0a1u);
  EXPECT_EQ(raster::unormFromFloat(two_and_half, 8, n), 3u);
  EXPECT_EQ(raster::unormFromFloat(two_and_half, 8, f), 2u);
  EXPECT_EQ(raster::unormFromFloat(128.5f / 255.0f, 8, f), 128u);
  int down = 0, up = 0;
  for (int k = 0; k < 255; ++k) {
    const auto b = static_cast<float>((k + 0.5) / 255.0);
    const uint32_t exact = raster::unormFromFloat(b, 8, n), flt = raster::unormFromFloat(b, 8, f);
    EXPECT_TRUE(flt + 1 >= exact && flt <= exact + 1) << k;
    down += flt + 1 == exact;
    up += flt == exact + 1;
  }
  EXPECT_EQ(down, 64);
  EXPECT_EQ(up, 63);
  EXPECT_EQ(raster::unormFromFloat(1.0f, 8, f), 255u);
  EXPECT_EQ(raster::unormFromFloat(std::nanf(""), 8, f), 0u);
}

TEST(UnormConversion, All256RoundTrip) {
  for (uint32_t k = 0; k < 256; ++k) {
    const float f = raster::floatFromUnorm(k, 8);
    EXPECT_EQ(f, static_cast<float>(k) / 255.0f);
    EXPECT_EQ(raster::unormFromFloat(f, 8, UnormRounding::AddHalfTruncate), k);
    EXPECT_EQ(raster::unormFromFloat(f, 8, UnormRounding::NearestEven), k);
    EXPECT_EQ(raster::unormFromFloat(f, 8, UnormRounding::Gallivm), k);
  }
  for (uint32_t k = 0; k < 65536; k += 257) {
    EXPECT_EQ(raster::unormFromFloat(raster::floatFromUnorm(k, 16), 16, UnormRounding::NearestEven),
              k);
  }
}

TEST(SnormConversion, D3D11Rule) {
  EXPECT_EQ(raster::snormFromFloat(1.0f, 8), 127);
  EXPECT_EQ(raster::snormFromFloat(-1.0f, 8), -127);
  EXPECT_EQ(raster::snormFromFloat(-2.0f, 8), -127);
  EXPECT_EQ(raster::snormFromFloat(std::nanf(""), 16), 0);
  EXPECT_EQ(raster::snormFromFloat(0.5f, 8), 64);  // 63.5 -> away from zero
  EXPECT_EQ(raster::snormFromFloat(-0.5f, 8), -64);
  EXPECT_EQ(raster::snormFromFloat(0.25f, 16), 8192);  // 8191.75 -> 8192
}

TEST(HalfConversion, EveryHalfRoundTrips) {
  for (uint32_t h = 0; h < 65536; ++h) {
    const float f = raster::floatFromHalf(static_cast<uint16_t>(h));
    const bool nan = (h & 0x7c00u) == 0x7c00u && (h & 0x3ffu) != 0;
    if (nan) {
      ASSERT_TRUE(std::isnan(f)) << h;
      ASSERT_TRUE(
          std::isnan(raster::floatFromHalf(raster::halfFromFloat(f, HalfRounding::NearestEven))));
      continue;
    }
    ASSERT_EQ(raster::halfFromFloat(f, HalfRounding::NearestEven), h) << h;
    ASSERT_EQ(raster::halfFromFloat(f, HalfRounding::TowardZeroSaturate), h) << h;
  }
}

TEST(HalfConversion, RoundingOverflowAndTies) {
  using R = HalfRounding;
  // 1 + 2^-11 is half-way between 1 and 1 + 2^-10: ties to even (1.0).
  EXPECT_EQ(raster::halfFromFloat(1.0f + 0x1p-11f, R::NearestEven), 0x3c00u);
  EXPECT_EQ(raster::halfFromFloat(1.0f + 3 * 0x1p-11f, R::NearestEven),
            0x3c02u);  // 1+3/2048 -> 1+2/1024
  EXPECT_EQ(raster::halfFromFloat(1.0f + 3 * 0x1p-11f, R::TowardZeroSaturate), 0x3c01u);
  // 65504 is the largest half; 65519.99 rounds down to it, 65520 rounds to infinity.
  EXPECT_EQ(raster::halfFromFloat(65519.0f, R::NearestEven), 0x7bffu);
  EXPECT_EQ(raster::halfFromFloat(65520.0f, R::NearestEven), 0x7c00u);
  EXPECT_EQ(raster::halfFromFloat(65520.0f, R::TowardZeroSaturate), 0x7bffu);
  EXPECT_EQ(raster::halfFromFloat(1e9f, R::TowardZeroSaturate), 0x7bffu);
  EXPECT_EQ(raster::halfFromFloat(-1e9f, R::TowardZeroSaturate), 0xfbffu);
  EXPECT_EQ(raster::halfFromFloat(INFINITY, R::TowardZeroSaturate), 0x7c00u);
  EXPECT_EQ(raster::halfFromFloat(-INFINITY, R::NearestEven), 0xfc00u);
  // Denormal halves: 2^-24 is the smallest; 2^-25 (a tie) goes to 0, just above it to 2^-24.
  EXPECT_EQ(raster::halfFromFloat(0x1p-24f, R::NearestEven), 0x0001u);
  EXPECT_EQ(raster::halfFromFloat(0x1p-25f, R::NearestEven), 0x0000u);
  EXPECT_EQ(raster::halfFromFloat(std::nextafter(0x1p-25f, 1.0f), R::NearestEven), 0x0001u);
  EXPECT_EQ(raster::halfFromFloat(std::nextafter(0x1p-24f, 1.0f), R::TowardZeroSaturate), 0x0001u);
  EXPECT_EQ(raster::halfFromFloat(3 * 0x1p-25f, R::NearestEven),
            0x0002u);  // 1.5 units: tie to even
  EXPECT_EQ(raster::halfFromFloat(-0.0f, R::NearestEven), 0x8000u);
  EXPECT_EQ(raster::halfFromFloat(std::nanf(""), R::NearestEven) & 0x7e00u, 0x7e00u);
}

TEST(Denormals, KeptOrFlushedToSignedZero) {
  const float d = 0x1p-130f;
  EXPECT_EQ(raster::applyDenormals(d, raster::Denormals::Keep), d);
  EXPECT_EQ(std::bit_cast<uint32_t>(raster::applyDenormals(d, raster::Denormals::FlushToZero)), 0u);
  EXPECT_EQ(std::bit_cast<uint32_t>(raster::applyDenormals(-d, raster::Denormals::FlushToZero)),
            0x80000000u);
  EXPECT_EQ(raster::applyDenormals(0x1p-126f, raster::Denormals::FlushToZero),
            0x1p-126f);  // smallest normal stays
}

TEST(IntegerOverflow, SaturateOrWrap) {
  using P = raster::IntegerOverflow;
  EXPECT_EQ(raster::integerOverflow(40000, -32768, 32767, P::Saturate), 32767);
  EXPECT_EQ(raster::integerOverflow(32768, -32768, 32767, P::Wrap), -32768);
  EXPECT_EQ(raster::integerOverflow(-32769, -32768, 32767, P::Wrap), 32767);
  EXPECT_EQ(raster::integerOverflow(-1, 0, 4294967295ll, P::Saturate), 0);
  EXPECT_EQ(raster::integerOverflow(-1, 0, 4294967295ll, P::Wrap), 4294967295ll);
}

TEST(PrecisionModel, PresetsAreNamedAndDistinct) {
  EXPECT_EQ(raster::describe(raster::referenceModel()), "reference");
  EXPECT_EQ(raster::describe(raster::d3d11Model()), "d3d11");
  EXPECT_EQ(raster::describe(raster::llvmpipeModel()), "llvmpipe");
  EXPECT_EQ(raster::presetModel("d3d11"), raster::d3d11Model());
  EXPECT_FALSE(raster::presetModel("opengl").has_value());
  raster::PrecisionModel m = raster::referenceModel();
  m.subtexel_bits = 6;
  EXPECT_NE(raster::describe(m).find("subtexel_bits=6"), std::string::npos);
  // The bilinear weights (1 - a)(1 - b) are products of two b-bit fractions:
  // exact in float's 24 bits up to b = 12, so 12 is the most a model may ask.
  m.subtexel_bits = 12;
  EXPECT_NO_THROW(raster::validateModel(m));
  m.subtexel_bits = 13;
  EXPECT_THROW(raster::validateModel(m), raster::InvalidArgument);
  const float a = 4095.0f / 4096.0f, b = 4093.0f / 4096.0f;  // 12 bits: exact product
  EXPECT_EQ(static_cast<double>((1.0f - a) * (1.0f - b)), 3.0 / (4096.0 * 4096.0));
  EXPECT_EQ(static_cast<double>(a * b), (4095.0 * 4093.0) / (4096.0 * 4096.0));
  const float c = 8191.0f / 8192.0f, e = 8189.0f / 8192.0f;  // 13 bits: 26-bit product, rounded
  EXPECT_NE(static_cast<double>(c * e), (8191.0 * 8189.0) / (8192.0 * 8192.0));
}

// Every preset's fields, as precision.md section 10 lists them.
TEST(PrecisionModel, PresetFieldsAreTheDocumentedOnes) {
  using namespace raster;
  const PrecisionModel r = referenceModel(), d = d3d11Model(), l = llvmpipeModel();
  EXPECT_EQ(r.unorm_rounding, UnormRounding::NearestEven);
  EXPECT_EQ(r.half_rounding, HalfRounding::NearestEven);
  EXPECT_EQ(r.denormals, Denormals::Keep);
  EXPECT_EQ(r.unorm8_blend, Unorm8Blend::Float);
  EXPECT_EQ(r.float_blend, FloatBlend::Products);
  EXPECT_EQ(d.unorm_rounding, UnormRounding::AddHalfTruncate);
  EXPECT_EQ(d.half_rounding, HalfRounding::TowardZeroSaturate);
  EXPECT_EQ(d.denormals, Denormals::FlushToZero);
  EXPECT_EQ(d.unorm8_blend, Unorm8Blend::Float);
  EXPECT_EQ(d.float_blend, FloatBlend::Products);
  EXPECT_EQ(l.unorm_rounding, UnormRounding::Gallivm);
  EXPECT_EQ(l.half_rounding, HalfRounding::TowardZeroSaturate);
  EXPECT_EQ(l.denormals, Denormals::FlushToZero);
  EXPECT_EQ(r.half_target_denormals, Denormals::Keep);
  EXPECT_EQ(d.half_target_denormals, Denormals::FlushToZero);
  EXPECT_EQ(l.half_target_denormals, Denormals::Keep);
  EXPECT_EQ(r.unorm16_blend, Unorm16Blend::Float);
  EXPECT_EQ(d.unorm16_blend, Unorm16Blend::Float);
  EXPECT_EQ(l.unorm16_blend, Unorm16Blend::Integer);
  EXPECT_EQ(l.unorm8_blend, Unorm8Blend::Integer);
  EXPECT_EQ(l.float_blend, FloatBlend::Gallivm);
  for (const PrecisionModel& m : {r, d}) {
    EXPECT_EQ(m.unorm_decode, UnormDecode::Divide);
    EXPECT_EQ(m.unorm8_filter, Unorm8Filter::Float);
    EXPECT_EQ(m.float_filter, FloatFilter::WeightedSum);
  }
  EXPECT_EQ(l.unorm_decode, UnormDecode::TimesReciprocal);
  EXPECT_EQ(l.unorm8_filter, Unorm8Filter::FixedPoint8);
  EXPECT_EQ(l.float_filter, FloatFilter::FusedLerp);
  for (const PrecisionModel& m : {r, d, l}) {
    EXPECT_EQ(m.integer_overflow, IntegerOverflow::Saturate);
    EXPECT_EQ(m.subtexel_bits, 8);
  }
  PrecisionModel g = r;
  g.float_blend = FloatBlend::Gallivm;
  EXPECT_NE(describe(g).find("float_blend=gallivm"), std::string::npos) << describe(g);
}

}  // namespace
