#include "pipeline/io/buffer_images.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "raster/texel.hpp"

namespace pipeline {

bool isEightBit(raster::ColorFormat f) {
  return f == raster::ColorFormat::RGBA8_UNORM || f == raster::ColorFormat::R8_UNORM;
}

Image8 surfaceBytes(const raster::ColorSurface& s) {
  if (!isEightBit(s.format())) throw std::invalid_argument("surfaceBytes: not an 8-bit format");
  Image8 img{s.width(), s.height(), raster::formatInfo(s.format()).channels, {}};
  img.pixels.assign(s.bytes().begin(), s.bytes().end());
  return img;
}

ImageF surfaceValues(const raster::ColorSurface& s) {
  const raster::FormatInfo info = raster::formatInfo(s.format());
  ImageF img{s.width(), s.height(), info.channels, {}};
  img.pixels.reserve(static_cast<size_t>(s.width()) * s.height() * info.channels);
  const bool integer = raster::isIntegerFormat(s.format());
  const int bpp = info.bytes_per_pixel;
  for (int y = 0; y < s.height(); ++y) {
    for (int x = 0; x < s.width(); ++x) {
      const uint8_t* p = s.row(y) + x * bpp;
      for (int c = 0; c < info.channels; ++c) {
        img.pixels.push_back(integer ? static_cast<float>(raster::decodeInteger(s.format(), p, c))
                                     : raster::decodeTexel(s.format(), p)[c]);
      }
    }
  }
  return img;
}

ImageF depthValues(const raster::DepthStencilSurface& s) {
  ImageF img{s.width(), s.height(), 1, {}};
  img.pixels.reserve(static_cast<size_t>(s.width()) * s.height());
  for (int y = 0; y < s.height(); ++y)
    for (int x = 0; x < s.width(); ++x)
      img.pixels.push_back(s.depthAt(x, y));
  return img;
}

Image8 stencilBytes(const raster::DepthStencilSurface& s) {
  Image8 img{s.width(), s.height(), 1, {}};
  img.pixels.assign(s.stencil().begin(), s.stencil().end());
  return img;
}

Image8 heatMap(const ImageF& image, int channel, float lo, float hi, bool signed_map) {
  // Control points of the ramps (RGB, 0..255), evaluated piecewise linearly.
  static constexpr uint8_t kRamp[5][3] = {
      {0, 0, 4}, {120, 28, 109}, {237, 105, 37}, {252, 255, 164}, {255, 255, 255}};
  static constexpr uint8_t kSigned[3][3] = {{33, 102, 172}, {247, 247, 247}, {178, 24, 43}};
  Image8 out{image.width, image.height, 3, {}};
  out.pixels.resize(static_cast<size_t>(image.width) * image.height * 3);
  const float range = hi - lo;
  for (size_t i = 0; i < static_cast<size_t>(image.width) * image.height; ++i) {
    const float v = image.pixels[i * image.channels + channel];
    uint8_t* q = &out.pixels[i * 3];
    if (std::isnan(v)) {
      q[0] = 0;
      q[1] = 255;
      q[2] = 255;
      continue;
    }
    const float t = range > 0.0f ? std::clamp((v - lo) / range, 0.0f, 1.0f) : 0.5f;
    const int segments = signed_map ? 2 : 4;
    const float f = t * static_cast<float>(segments);
    const int k = std::min(static_cast<int>(f), segments - 1);
    const float a = f - static_cast<float>(k);
    for (int c = 0; c < 3; ++c) {
      const float c0 = signed_map ? kSigned[k][c] : kRamp[k][c];
      const float c1 = signed_map ? kSigned[k + 1][c] : kRamp[k + 1][c];
      q[c] = static_cast<uint8_t>(c0 + (c1 - c0) * a + 0.5f);
    }
  }
  return out;
}

Image8 packedBitsView(const raster::ColorSurface& s, int x0, int y0, int w, int h) {
  const raster::FormatInfo info = raster::formatInfo(s.format());
  x0 = std::clamp(x0, 0, s.width());
  y0 = std::clamp(y0, 0, s.height());
  w = std::clamp(w, 0, s.width() - x0);
  h = std::clamp(h, 0, s.height() - y0);
  if (w == 0 || h == 0) throw std::invalid_argument("packedBitsView: empty region");
  constexpr int kDot = 3;
  const int cell_w = info.bits * kDot + 1, cell_h = info.channels * kDot + 1;
  Image8 out{w * cell_w + 1, h * cell_h + 1, 1, {}};
  out.pixels.assign(static_cast<size_t>(out.width) * out.height, 128);  // grid lines
  for (int ty = 0; ty < h; ++ty) {
    for (int tx = 0; tx < w; ++tx) {
      const uint8_t* p = s.row(y0 + ty) + (x0 + tx) * info.bytes_per_pixel;
      for (int c = 0; c < info.channels; ++c) {
        // Channel c's raw bits, little-endian in memory as stored.
        uint64_t raw = 0;
        const int bytes = info.bits / 8;
        std::memcpy(&raw, p + c * bytes, static_cast<size_t>(bytes));
        for (int b = 0; b < info.bits; ++b) {
          const bool set = (raw >> (info.bits - 1 - b)) & 1u;
          for (int dy = 0; dy < kDot; ++dy) {
            for (int dx = 0; dx < kDot; ++dx) {
              const int X = tx * cell_w + 1 + b * kDot + dx, Y = ty * cell_h + 1 + c * kDot + dy;
              out.pixels[static_cast<size_t>(Y) * out.width + X] = set ? 255 : 24;
            }
          }
        }
      }
    }
  }
  return out;
}

Image8 toRgb(const Image8& image) {
  if (image.channels == 3) return image;
  Image8 out{image.width, image.height, 3, {}};
  out.pixels.resize(static_cast<size_t>(image.width) * image.height * 3);
  for (size_t i = 0; i < static_cast<size_t>(image.width) * image.height; ++i) {
    for (int c = 0; c < 3; ++c) {
      out.pixels[i * 3 + c] = image.channels < 3 ? image.pixels[i * image.channels]
                                                 : image.pixels[i * image.channels + c];
    }
  }
  return out;
}

SheetLayout sheetLayout(const std::vector<Image8>& images, int columns, int gap) {
  if (images.empty() || columns <= 0) throw std::invalid_argument("contactSheet: no images");
  SheetLayout l;
  for (const Image8& im : images) {
    l.cell_width = std::max(l.cell_width, im.width);
    l.cell_height = std::max(l.cell_height, im.height);
  }
  const int n = static_cast<int>(images.size());
  l.columns = std::min(columns, n);
  l.rows = (n + l.columns - 1) / l.columns;
  l.gap = gap;
  return l;
}

Image8 contactSheet(const std::vector<Image8>& images, int columns, int gap) {
  const SheetLayout l = sheetLayout(images, columns, gap);
  const int n = static_cast<int>(images.size());
  const int cols = l.columns, rows = l.rows, cw = l.cell_width, ch = l.cell_height;
  Image8 out{cols * cw + (cols + 1) * gap, rows * ch + (rows + 1) * gap, 3, {}};
  out.pixels.assign(static_cast<size_t>(out.width) * out.height * 3, 40);
  for (int i = 0; i < n; ++i) {
    const Image8 rgb = toRgb(images[i]);
    const int ox = gap + (i % cols) * (cw + gap), oy = gap + (i / cols) * (ch + gap);
    for (int y = 0; y < rgb.height; ++y) {
      std::memcpy(&out.pixels[(static_cast<size_t>(oy + y) * out.width + ox) * 3],
                  &rgb.pixels[static_cast<size_t>(y) * rgb.width * 3],
                  static_cast<size_t>(rgb.width) * 3);
    }
  }
  return out;
}

}  // namespace pipeline
