// Images through OpenImageIO round-trip bit-exactly; writes are atomic; the
// derived views (heat map, packed bits, contact sheet) have the documented
// values at their edges.
#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <thread>

#include <OpenImageIO/imageio.h>

#include "pipeline/io/atomic_file.hpp"
#include "pipeline/io/buffer_images.hpp"
#include "pipeline/io/heat_legend.hpp"
#include "pipeline/io/image_io.hpp"
#include "pipeline/io/sheet_labels.hpp"
#include "pipeline/scene/input_error.hpp"
#include "tests/pipeline/test_paths.hpp"
#include "tests/support/random_triangles.hpp"

namespace {

// An EXR carries no timestamp (OpenEXR's capDate would hold the clock), so
// the same image written twice, a second apart, is the same file bytes:
// outputs can be compared with sha256sum.
TEST(ImageIo, TheSameImageWrittenTwiceIsTheSameBytes) {
  const std::string dir = testing_support::scratchDir();
  const pipeline::ImageF img{3, 2, 1, {0.0f, 0.25f, 0.5f, 0.75f, 1.0f, 2.0f}};
  pipeline::writeExr(dir + "/a.exr", img);
  {
    auto in = OIIO::ImageInput::open(dir + "/a.exr");
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().get_string_attribute("DateTime"), "");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // capDate has whole seconds
  pipeline::writeExr(dir + "/b.exr", img);
  EXPECT_EQ(testing_support::readText(dir + "/a.exr"), testing_support::readText(dir + "/b.exr"));
}

TEST(ImageIo, PngRoundTripsEveryByte) {
  const std::string dir = testing_support::scratchDir();
  testing_support::Pcg32 rng(7);
  for (int channels : {1, 3, 4}) {
    pipeline::Image8 img{37, 23, channels, {}};
    for (int i = 0; i < 37 * 23 * channels; ++i)
      img.pixels.push_back(static_cast<uint8_t>(rng.next()));
    const std::string path = dir + "/c" + std::to_string(channels) + ".png";
    pipeline::writePng(path, img);
    const pipeline::Image8 back = pipeline::readImage8(path);
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_EQ(back.channels, channels);
    EXPECT_EQ(back.pixels, img.pixels);
  }
}

TEST(ImageIo, ExrRoundTripsEveryFloatBit) {
  const std::string dir = testing_support::scratchDir();
  testing_support::Pcg32 rng(11);
  pipeline::ImageF img{19, 7, 4, {}};
  for (int i = 0; i < 19 * 7 * 4; ++i) {
    // Any finite bit pattern, denormals and -0 included.
    uint32_t bits = rng.next();
    if (((bits >> 23) & 0xff) == 0xff) bits &= ~(1u << 30);
    img.pixels.push_back(std::bit_cast<float>(bits));
  }
  img.pixels[0] = -0.0f;
  img.pixels[1] = 1.0e-45f;
  pipeline::writeExr(dir + "/v.exr", img);
  const pipeline::ImageF back = pipeline::readImageF(dir + "/v.exr");
  ASSERT_EQ(back.pixels.size(), img.pixels.size());
  EXPECT_EQ(0, std::memcmp(back.pixels.data(), img.pixels.data(), img.pixels.size() * 4));
}

TEST(ImageIo, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  const std::string dir = testing_support::scratchDir();
  const std::string path = dir + "/keep.png";
  pipeline::writePng(path, pipeline::Image8{2, 2, 1, {1, 2, 3, 4}});
  EXPECT_THROW(pipeline::writeAtomically(path,
                                         [](const std::string& temp) {
                                           testing_support::writeText(temp, "half");
                                           throw std::runtime_error("interrupted");
                                         }),
               std::runtime_error);
  EXPECT_EQ(pipeline::readImage8(path).pixels, (std::vector<uint8_t>{1, 2, 3, 4}));
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir))
    ++files;
  EXPECT_EQ(files, 1);
}

TEST(ImageIo, UnreadableImagesAreInputErrors) {
  const std::string dir = testing_support::scratchDir();
  testing_support::writeText(dir + "/bad.png", "not a png");
  EXPECT_THROW(pipeline::readImage8(dir + "/bad.png"), pipeline::InputError);
  EXPECT_THROW(pipeline::readImage8(dir + "/none.png"), pipeline::InputError);
}

TEST(BufferImages, HeatMapEndsAndMiddle) {
  const pipeline::ImageF v{4, 1, 1, {0.0f, 0.5f, 1.0f, std::numeric_limits<float>::quiet_NaN()}};
  const pipeline::Image8 h = pipeline::heatMap(v, 0, 0.0f, 1.0f);
  EXPECT_EQ(std::vector<uint8_t>(h.pixels.begin(), h.pixels.begin() + 3),
            (std::vector<uint8_t>{0, 0, 4}));  // ramp start
  EXPECT_EQ(std::vector<uint8_t>(h.pixels.begin() + 3, h.pixels.begin() + 6),
            (std::vector<uint8_t>{237, 105, 37}));  // control point 2 of 4
  EXPECT_EQ(std::vector<uint8_t>(h.pixels.begin() + 6, h.pixels.begin() + 9),
            (std::vector<uint8_t>{255, 255, 255}));
  EXPECT_EQ(std::vector<uint8_t>(h.pixels.begin() + 9, h.pixels.end()),
            (std::vector<uint8_t>{0, 255, 255}));  // NaN is cyan
  const pipeline::Image8 s = pipeline::heatMap(pipeline::ImageF{1, 1, 1, {0.0f}}, 0, -1, 1, true);
  EXPECT_EQ(s.pixels, (std::vector<uint8_t>{247, 247, 247}));  // zero error is white
}

// The scale bar: the image unchanged on top, the ramp under it from the
// scale's low colour at the left edge to its high colour at the right, a
// white tick under each labelled value; a narrow image is padded to the
// bar's minimum width.
TEST(BufferImages, ScaleBarDrawsTheRampUnderTheImage) {
  const pipeline::ImageF v{2, 1, 1, {0.0f, 1.0f}};
  const pipeline::Image8 h = pipeline::heatMap(v, 0, 0.0f, 1.0f);
  const pipeline::Image8 b = pipeline::withScaleBar(h, pipeline::unitScale());
  ASSERT_EQ(b.width, pipeline::kMinScaleBarWidth);
  ASSERT_GT(b.height, 10);
  auto at = [&](int x, int y) {
    const size_t i = (static_cast<size_t>(y) * b.width + x) * 3;
    return std::vector<uint8_t>(b.pixels.begin() + i, b.pixels.begin() + i + 3);
  };
  EXPECT_EQ(at(0, 0), (std::vector<uint8_t>{0, 0, 4}));
  EXPECT_EQ(at(1, 0), (std::vector<uint8_t>{255, 255, 255}));
  const int strip = 1 + 3;  // the image's height and the gap
  EXPECT_EQ(at(0, strip), (std::vector<uint8_t>{0, 0, 4}));
  EXPECT_EQ(at(b.width - 1, strip), (std::vector<uint8_t>{255, 255, 255}));
  EXPECT_EQ(at(b.width / 2, strip + 10), (std::vector<uint8_t>{255, 255, 255}));  // tick at 0.5
  EXPECT_EQ(at(b.width / 2 - 5, strip + 10), (std::vector<uint8_t>{24, 24, 24}));
  const pipeline::Image8 s = pipeline::withScaleBar(pipeline::heatMap(v, 0, -1.0f, 1.0f, true),
                                                    pipeline::signedScale(1.0f));
  EXPECT_EQ(std::vector<uint8_t>(s.pixels.begin() + (4 * s.width) * 3,
                                 s.pixels.begin() + (4 * s.width) * 3 + 3),
            (std::vector<uint8_t>{33, 102, 172}));  // blue at -1
}

TEST(BufferImages, PackedBitsShowEachBitMostSignificantFirst) {
  raster::ColorSurface s(1, 1, raster::ColorFormat::R16_SINT);
  s.clearInteger(0x4001);  // bits 14 and 0
  const pipeline::Image8 b = pipeline::packedBitsView(s, 0, 0, 1, 1);
  EXPECT_EQ(b.width, 16 * 3 + 2);
  EXPECT_EQ(b.height, 3 + 2);
  auto at = [&](int bit) {
    return b.pixels[static_cast<size_t>(2) * b.width + 1 + (15 - bit) * 3 + 1];
  };
  EXPECT_EQ(at(15), 24);
  EXPECT_EQ(at(14), 255);
  EXPECT_EQ(at(1), 24);
  EXPECT_EQ(at(0), 255);
  EXPECT_EQ(b.pixels[0], 128);  // grid line
}

TEST(BufferImages, ContactSheetPlacesImagesInRowsWithGaps) {
  const pipeline::Image8 a{2, 2, 1, {200, 200, 200, 200}};
  const pipeline::Image8 c{2, 2, 3, std::vector<uint8_t>(12, 9)};
  const pipeline::Image8 sheet = pipeline::contactSheet({a, c, a}, 2, 1);
  EXPECT_EQ(sheet.width, 2 * 2 + 3);
  EXPECT_EQ(sheet.height, 2 * 2 + 3);
  auto px = [&](int x, int y) {
    return sheet.pixels[(static_cast<size_t>(y) * sheet.width + x) * 3];
  };
  EXPECT_EQ(px(0, 0), 40);   // gap
  EXPECT_EQ(px(1, 1), 200);  // first image, grey expanded
  EXPECT_EQ(px(4, 1), 9);    // second image
  EXPECT_EQ(px(1, 4), 200);  // third image, second row
  EXPECT_EQ(px(4, 4), 40);   // empty cell
}

// The labelled sheet: the unlabelled sheet unchanged at the bands' offset;
// text (white-ish pixels) in each labelled column's and row's band and
// nowhere else in the bands, more of it for a longer label; a font that
// cannot be loaded gives nullopt.
TEST(SheetLabels, DrawsEachColumnsAndRowsLabelInItsBand) {
  std::vector<pipeline::Image8> cells;
  for (uint8_t v : {60, 120, 180, 90, 150, 210})
    cells.push_back({140, 100, 1, std::vector<uint8_t>(140 * 100, v)});
  const pipeline::SheetLabels labels{{"a", "", "wedge02"}, {"lit", "V\n0 black\n1 white"}};
  const std::optional<pipeline::Image8> out = pipeline::labeledContactSheet(cells, 3, labels);
  ASSERT_TRUE(out.has_value()) << "the label font " << pipeline::kLabelFont;
  const pipeline::Image8 plain = pipeline::contactSheet(cells, 3);
  const int top = out->height - plain.height, left = out->width - plain.width;
  EXPECT_EQ(top, 2 * 11);  // the font size: 140 / 14 = 10, at least 11
  EXPECT_GT(left, 0);
  int moved = 0;
  for (int y = 0; y < plain.height; ++y)
    for (int x = 0; x < plain.width * 3; ++x)
      moved += out->pixels[(static_cast<size_t>(y + top) * out->width) * 3 + left * 3 + x] !=
               plain.pixels[static_cast<size_t>(y) * plain.width * 3 + x];
  EXPECT_EQ(moved, 0);
  auto textIn = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        n += out->pixels[(static_cast<size_t>(y) * out->width + x) * 3] > 128;
    return n;
  };
  const int cell = 140 + 4;
  const int a = textIn(left + 4, 0, left + cell, top);
  const int empty = textIn(left + 4 + cell, 0, left + 2 * cell, top);
  const int wedge = textIn(left + 4 + 2 * cell, 0, out->width, top);
  EXPECT_GT(a, 0);
  EXPECT_EQ(empty, 0);
  EXPECT_GT(wedge, 3 * a);
  EXPECT_GT(textIn(0, top, left, top + 104), 0);  // "lit"
  EXPECT_GT(textIn(0, top + 104, left, out->height), 2 * textIn(0, top, left, top + 104));
  EXPECT_EQ(textIn(0, 0, left, top), 0);  // the corner
  EXPECT_FALSE(pipeline::labeledContactSheet(cells, 3, labels, 4, "/no/such/font.ttf"));
}

}  // namespace
