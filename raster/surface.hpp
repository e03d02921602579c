// Render targets: colour surfaces and the depth/stencil surface with its
// hierarchical-depth summary. Storage is linear, row 0 at the top; each tile
// worker writes only the pixels of its own tile, so no locking is needed.
// A Framebuffer names the surfaces one draw renders into.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec4.hpp>

#include "raster/depth_stencil.hpp"
#include "raster/format.hpp"
#include "raster/limits.hpp"
#include "raster/plane_memory.hpp"
#include "raster/precision_model.hpp"

namespace raster {

inline constexpr int bytesPerPixel(ColorFormat f) {
  return formatInfo(f).bytes_per_pixel;
}

class ColorSurface {
 public:
  ColorSurface(int width, int height, ColorFormat format = ColorFormat::RGBA8_UNORM);

  int width() const { return width_; }
  int height() const { return height_; }
  ColorFormat format() const { return format_; }
  int pitch() const { return width_ * bytesPerPixel(format_); }  // bytes per row

  // RGBA8_UNORM only: the four bytes as they are.
  void clear(const std::array<uint8_t, 4>& rgba);
  // Any non-integer format: value encoded by the format's rule under the model.
  void clearColor(const glm::vec4& value, const PrecisionModel& model = referenceModel());
  // Integer formats: value saturated to the format's range.
  void clearInteger(int64_t value);
  // Decoded texel (texel.hpp): float view, missing channels (0, 0, 0, 1).
  glm::vec4 texel(int x, int y) const;
  uint8_t* row(int y) { return bytes_.data() + static_cast<size_t>(y) * pitch(); }
  const uint8_t* row(int y) const { return bytes_.data() + static_cast<size_t>(y) * pitch(); }
  std::span<const uint8_t> bytes() const { return bytes_; }

 private:
  int width_, height_;
  ColorFormat format_;
  Plane<uint8_t> bytes_;
  void fillWith(std::span<const uint8_t> texel);  // every pixel = texel
};

// Depth keys (see depth_stencil.hpp) and 8-bit stencil, one plane after the other, plus
// per 8x8 block the exact min and max depth key of the block's pixels
// (pixels outside the surface do not count). The rasterizer keeps the summary
// exact: every block it writes depth into is re-summarised before it moves on.
class DepthStencilSurface {
 public:
  DepthStencilSurface(int width, int height, DepthFormat format);
  // The planes are views into one allocation: moved, never copied.
  DepthStencilSurface(const DepthStencilSurface&) = delete;
  DepthStencilSurface& operator=(const DepthStencilSurface&) = delete;
  DepthStencilSurface(DepthStencilSurface&&) noexcept = default;
  DepthStencilSurface& operator=(DepthStencilSurface&&) noexcept = default;

  int width() const { return width_; }
  int height() const { return height_; }
  DepthFormat format() const { return format_; }

  // depth is clamped to [0, 1] and converted by the format's rule.
  void clear(float depth, uint8_t stencil);
  void clearDepth(float depth);
  void clearStencil(uint8_t stencil);

  uint32_t depthKeyAt(int x, int y) const { return depth_[index(x, y)]; }
  float depthAt(int x, int y) const { return depthFromKey(format_, depthKeyAt(x, y)); }
  uint8_t stencilAt(int x, int y) const { return stencil_[index(x, y)]; }
  std::span<const uint32_t> depthKeys() const { return depth_; }
  std::span<const uint8_t> stencil() const { return stencil_; }

  // Raw access for the rasterizer; callers that write depth through it
  // must call summarizeBlock() for each block they touched.
  uint32_t* depthRow(int y) { return depth_.data() + static_cast<size_t>(y) * width_; }
  uint8_t* stencilRow(int y) { return stencil_.data() + static_cast<size_t>(y) * width_; }
  const uint32_t* depthRow(int y) const { return depth_.data() + static_cast<size_t>(y) * width_; }
  const uint8_t* stencilRow(int y) const {
    return stencil_.data() + static_cast<size_t>(y) * width_;
  }
  uint32_t blockMin(int bx, int by) const { return hiz_min_[blockIndex(bx, by)]; }
  uint32_t blockMax(int bx, int by) const { return hiz_max_[blockIndex(bx, by)]; }
  void summarizeBlock(int bx, int by);
  // For a caller that has just computed the exact min and max of a block.
  void setBlockSummary(int bx, int by, uint32_t lo, uint32_t hi) {
    hiz_min_[blockIndex(bx, by)] = lo;
    hiz_max_[blockIndex(bx, by)] = hi;
  }

 private:
  size_t index(int x, int y) const { return static_cast<size_t>(y) * width_ + x; }
  size_t blockIndex(int bx, int by) const { return static_cast<size_t>(by) * blocks_x_ + bx; }

  int width_, height_, blocks_x_, blocks_y_;
  DepthFormat format_;
  // Depth keys then stencil bytes in one plane (5 bytes a pixel): a 512 x
  // 512 surface is one huge page, where a separate 256 KiB stencil plane
  // would be 64 small pages faulted in one by one (plane_memory.hpp).
  Plane<uint32_t> storage_;
  std::span<uint32_t> depth_;
  std::span<uint8_t> stencil_;
  std::vector<uint32_t> hiz_min_, hiz_max_;
};

struct Framebuffer {
  std::array<ColorSurface*, kMaxColorTargets> color{};
  DepthStencilSurface* depth_stencil = nullptr;
};

}  // namespace raster
