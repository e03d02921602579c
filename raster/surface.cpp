#include "raster/surface.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "raster/error.hpp"
#include "raster/texel.hpp"

namespace raster {
namespace {

void checkSize(const char* what, int width, int height) {
  if (width <= 0 || height <= 0 || width > kMaxSurfaceSize || height > kMaxSurfaceSize) {
    throw InvalidArgument(std::string(what) + ": size " + std::to_string(width) + "x" +
                          std::to_string(height) + " is outside 1..8192 on a side");
  }
}

}  // namespace

ColorSurface::ColorSurface(int width, int height, ColorFormat format)
    : width_(width), height_(height), format_(format) {
  checkSize("ColorSurface", width, height);
  if (static_cast<int>(format) >= kColorFormatCount)
    throw InvalidArgument("ColorSurface: unknown format");
  bytes_.assign(static_cast<size_t>(width) * height * bytesPerPixel(format), 0);
}

void ColorSurface::clear(const std::array<uint8_t, 4>& rgba) {
  if (format_ != ColorFormat::RGBA8_UNORM) {
    throw InvalidArgument(std::string("ColorSurface::clear(bytes) needs RGBA8_UNORM, surface is ") +
                          formatInfo(format_).name);
  }
  fillWith(rgba);
}

void ColorSurface::clearColor(const glm::vec4& value, const PrecisionModel& model) {
  if (isIntegerFormat(format_))
    throw InvalidArgument("ColorSurface::clearColor on an integer format");
  const int bpp = bytesPerPixel(format_);
  std::vector<uint8_t> texel(static_cast<size_t>(bpp));
  for (int c = 0; c < formatInfo(format_).channels; ++c)
    encodeChannel(format_, texel.data(), c, value[c], model);
  fillWith(texel);
}

void ColorSurface::clearInteger(int64_t value) {
  if (!isIntegerFormat(format_))
    throw InvalidArgument("ColorSurface::clearInteger on a non-integer format");
  const int bpp = bytesPerPixel(format_);
  std::vector<uint8_t> texel(static_cast<size_t>(bpp));
  encodeInteger(format_, texel.data(), value, IntegerOverflow::Saturate);
  fillWith(texel);
}

// The texel repeated over the surface: the filled part doubled by one
// memcpy each time (a copy of the texel per pixel was a call per pixel,
// 17% of ssv03's receiver-positions pass; bench/README.md).
void ColorSurface::fillWith(std::span<const uint8_t> texel) {
  if (bytes_.empty()) return;
  std::memcpy(bytes_.data(), texel.data(), texel.size());
  for (size_t filled = texel.size(); filled < bytes_.size(); filled *= 2)
    std::memcpy(bytes_.data() + filled, bytes_.data(), std::min(filled, bytes_.size() - filled));
}

glm::vec4 ColorSurface::texel(int x, int y) const {
  return decodeTexel(format_, row(y) + static_cast<size_t>(x) * bytesPerPixel(format_));
}

DepthStencilSurface::DepthStencilSurface(int width, int height, DepthFormat format)
    : width_(width),
      height_(height),
      blocks_x_((width + kBlockSize - 1) / kBlockSize),
      blocks_y_((height + kBlockSize - 1) / kBlockSize),
      format_(format) {
  checkSize("DepthStencilSurface", width, height);
  if (format != DepthFormat::D24_UNORM_S8_UINT && format != DepthFormat::D32_FLOAT_S8_UINT) {
    throw InvalidArgument("DepthStencilSurface: unknown format");
  }
  const size_t n = static_cast<size_t>(width) * height;
  storage_.assign(n + (n + 3) / 4, 0);
  depth_ = std::span<uint32_t>(storage_.data(), n);
  stencil_ = std::span<uint8_t>(reinterpret_cast<uint8_t*>(storage_.data() + n), n);
  hiz_min_.assign(static_cast<size_t>(blocks_x_) * blocks_y_, 0);
  hiz_max_.assign(hiz_min_.size(), 0);
}

void DepthStencilSurface::clear(float depth, uint8_t stencil) {
  clearDepth(depth);
  clearStencil(stencil);
}

void DepthStencilSurface::clearDepth(float depth) {
  const uint32_t key = depthKey(format_, clampDepth(depth, 0.0f, 1.0f));
  std::fill(depth_.begin(), depth_.end(), key);
  std::fill(hiz_min_.begin(), hiz_min_.end(), key);
  std::fill(hiz_max_.begin(), hiz_max_.end(), key);
}

void DepthStencilSurface::clearStencil(uint8_t stencil) {
  std::fill(stencil_.begin(), stencil_.end(), stencil);
}

void DepthStencilSurface::summarizeBlock(int bx, int by) {
  const int x0 = bx * kBlockSize, y0 = by * kBlockSize;
  const int x1 = std::min(x0 + kBlockSize, width_), y1 = std::min(y0 + kBlockSize, height_);
  uint32_t lo = UINT32_MAX, hi = 0;
  if (x1 - x0 == kBlockSize) {  // fixed-length rows: vectorized
    for (int y = y0; y < y1; ++y) {
      const uint32_t* r = depth_.data() + index(x0, y);
      for (int i = 0; i < kBlockSize; ++i) {
        lo = r[i] < lo ? r[i] : lo;
        hi = r[i] > hi ? r[i] : hi;
      }
    }
    hiz_min_[blockIndex(bx, by)] = lo;
    hiz_max_[blockIndex(bx, by)] = hi;
    return;
  }
  for (int y = y0; y < y1; ++y) {
    const uint32_t* r = depth_.data() + index(0, y);
    for (int x = x0; x < x1; ++x) {
      lo = std::min(lo, r[x]);
      hi = std::max(hi, r[x]);
    }
  }
  hiz_min_[blockIndex(bx, by)] = lo;
  hiz_max_[blockIndex(bx, by)] = hi;
}

}  // namespace raster
