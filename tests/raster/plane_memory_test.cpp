// Surface planes: large ones on 2 MiB boundaries and reused at the same
// capacity, small ones on the ordinary heap; either way a new surface reads
// as zeros, whatever the plane held before.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "raster/plane_memory.hpp"
#include "raster/surface.hpp"

namespace {

TEST(PlaneMemory, CapacityIsWholeHugePagesFromTheThresholdOn) {
  EXPECT_EQ(raster::planeCapacityBytes(0), 0u);
  EXPECT_EQ(raster::planeCapacityBytes((1u << 20) - 1), (1u << 20) - 1);
  EXPECT_EQ(raster::planeCapacityBytes(1u << 20), 2u << 20);
  EXPECT_EQ(raster::planeCapacityBytes(2u << 20), 2u << 20);
  EXPECT_EQ(raster::planeCapacityBytes((2u << 20) + 1), 4u << 20);
}

TEST(PlaneMemory, ALargePlaneIsMappedAlignedThenReusedAndReadsAsZeros) {
  raster::releasePooledPlanes();
  const raster::PlaneStats before = raster::planeStats();
  const uint8_t* first = nullptr;
  {
    raster::ColorSurface s(1024, 1024, raster::ColorFormat::RGBA8_UNORM);  // 4 MiB
    first = s.row(0);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(first) % raster::kHugePageBytes, 0u);
    std::fill(s.row(0), s.row(0) + s.pitch() * 1024, uint8_t{0xab});
  }
  const raster::PlaneStats freed = raster::planeStats();
  EXPECT_EQ(freed.mapped, before.mapped + 1);
  EXPECT_EQ(freed.pooled_bytes, before.pooled_bytes + (4u << 20));

  raster::ColorSurface again(512, 2048, raster::ColorFormat::RGBA8_UNORM);  // the same 4 MiB
  const raster::PlaneStats after = raster::planeStats();
  EXPECT_EQ(after.mapped, freed.mapped);
  EXPECT_EQ(after.reused, freed.reused + 1);
  EXPECT_EQ(again.row(0), first);
  const std::span<const uint8_t> bytes = again.bytes();
  EXPECT_TRUE(std::all_of(bytes.begin(), bytes.end(), [](uint8_t b) { return b == 0; }));
}

TEST(PlaneMemory, SmallPlanesAndOtherCapacitiesAreNotTakenFromThePool) {
  raster::releasePooledPlanes();
  { raster::ColorSurface big(1024, 1024, raster::ColorFormat::RGBA32F); }  // 16 MiB pooled
  const raster::PlaneStats before = raster::planeStats();
  raster::ColorSurface small(256, 256, raster::ColorFormat::RGBA8_UNORM);    // 256 KiB
  raster::ColorSurface other(1024, 1024, raster::ColorFormat::RGBA8_UNORM);  // 4 MiB
  const raster::PlaneStats after = raster::planeStats();
  EXPECT_EQ(after.reused, before.reused);
  EXPECT_EQ(after.mapped, before.mapped + 1);  // `other`; `small` is not a large plane
  EXPECT_EQ(after.pooled_bytes, before.pooled_bytes);
}

TEST(PlaneMemory, DepthAndStencilShareOnePlaneThatIsReused) {
  raster::releasePooledPlanes();
  { raster::DepthStencilSurface a(1024, 1024, raster::DepthFormat::D24_UNORM_S8_UINT); }
  const raster::PlaneStats before = raster::planeStats();
  raster::DepthStencilSurface b(1024, 1024, raster::DepthFormat::D24_UNORM_S8_UINT);
  b.clear(0.5f, 3);
  const raster::PlaneStats after = raster::planeStats();
  EXPECT_EQ(after.mapped, before.mapped);
  EXPECT_EQ(after.reused, before.reused + 1);  // depth keys and stencil: one 5 MiB plane
  EXPECT_EQ(b.stencilAt(1023, 1023), 3);
  EXPECT_EQ(b.depthKeyAt(1023, 1023),
            raster::depthKey(raster::DepthFormat::D24_UNORM_S8_UINT, 0.5f));
  // The stencil bytes follow the last depth key in the same allocation.
  EXPECT_EQ(static_cast<const void*>(b.stencil().data()),
            static_cast<const void*>(b.depthKeys().data() + b.depthKeys().size()));
}

TEST(PlaneMemory, ReleaseEmptiesThePoolAndTheNextPlaneIsMappedAgain) {
  { raster::ColorSurface s(1024, 1024, raster::ColorFormat::R32F); }
  EXPECT_GE(raster::planeStats().pooled_bytes, 4u << 20);
  raster::releasePooledPlanes();
  const raster::PlaneStats before = raster::planeStats();
  EXPECT_EQ(before.pooled_bytes, 0u);
  raster::ColorSurface again(1024, 1024, raster::ColorFormat::R32F);
  again.clearColor(glm::vec4(0.25f));
  EXPECT_EQ(raster::planeStats().mapped, before.mapped + 1);
  EXPECT_EQ(again.texel(1023, 1023).r, 0.25f);
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// The huge-page rounding must not hide an overrun from the sanitizer suite.
TEST(PlaneMemoryDeathTest, AWritePastALargePlaneIsReportedUnderAddressSanitizer) {
  if (!kAddressSanitizer) GTEST_SKIP() << "only an AddressSanitizer build can see it";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        raster::ColorSurface s(1100, 1000, raster::ColorFormat::R8_UNORM);  // 1,100,000 bytes
        volatile uint8_t* past = s.row(999) + 1100;
        *past = 1;
      },
      "AddressSanitizer");
}

}  // namespace
