// ColorSurface's clears: every texel of any size holds the encoded value
// (the fill doubles its filled part, so sizes that are not powers of two
// end on a partial copy).
#include <gtest/gtest.h>

#include <cstring>
#include <utility>

#include "raster/surface.hpp"

namespace {

// Every pixel's bytes equal `texel`.
void expectEveryTexel(const raster::ColorSurface& s, const uint8_t* texel, int bpp) {
  int differ = 0;
  for (int y = 0; y < s.height(); ++y) {
    for (int x = 0; x < s.width(); ++x)
      differ += std::memcmp(s.row(y) + static_cast<size_t>(x) * bpp, texel, bpp) != 0;
  }
  EXPECT_EQ(differ, 0) << s.width() << " x " << s.height();
}

TEST(ColorSurface, ClearsFillEveryTexelOfAnySize) {
  const std::pair<int, int> sizes[] = {{1, 1}, {3, 5}, {7, 3}, {1, 1000}, {33, 17}};
  for (const auto& [w, h] : sizes) {
    raster::ColorSurface f32(w, h, raster::ColorFormat::RGBA32F);
    f32.clearColor({1.5f, -2.0f, 0.25f, 1e30f});
    const float want32[4] = {1.5f, -2.0f, 0.25f, 1e30f};
    expectEveryTexel(f32, reinterpret_cast<const uint8_t*>(want32), 16);

    raster::ColorSurface f16(w, h, raster::ColorFormat::RGBA16F);
    f16.clearColor({1.0f, -2.0f, 0.5f, 65504.0f});
    const uint16_t want16[4] = {0x3c00, 0xc000, 0x3800, 0x7bff};
    expectEveryTexel(f16, reinterpret_cast<const uint8_t*>(want16), 8);

    raster::ColorSurface i16(w, h, raster::ColorFormat::R16_SINT);
    i16.clearInteger(-40000);  // saturates to -32768 (0x8000)
    const int16_t want_i16 = -32768;
    expectEveryTexel(i16, reinterpret_cast<const uint8_t*>(&want_i16), 2);

    raster::ColorSurface rgba8(w, h);
    rgba8.clear({1, 2, 3, 250});
    const uint8_t want8[4] = {1, 2, 3, 250};
    expectEveryTexel(rgba8, want8, 4);
  }
}

}  // namespace
