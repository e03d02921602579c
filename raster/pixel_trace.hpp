// Pixel history, as RenderDoc shows it: every fragment that reached one pixel
// during the draws of a device — the pass and draw it came from, its
// primitive, which test rejected it or that it was written, the program's
// outputs, each target's value before and after blending, and whether a
// channel saturated, wrapped or overflowed. The tile rasterizer records into
// it only in the tile that holds the pixel, through a separate instantiation
// chosen per tile, so a device without a trace runs exactly the code it runs
// without this feature. Draws keep their order (the pixel's tile runs its
// triangles in submission order), so the history is deterministic.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "raster/format.hpp"
#include "raster/limits.hpp"

namespace raster {

enum class FragmentFate : uint8_t {
  Scissor,       // outside the scissor rectangle
  HiZ,           // its whole 8x8 block rejected by hierarchical depth
  DepthBounds,   // depth-bounds test
  EarlyStencil,  // stencil test before the program
  EarlyDepth,    // depth test before the program
  Discarded,     // the program discarded it
  LateStencil,   // stencil test after the program
  LateDepth,     // depth test after the program
  Written,       // passed everything: depth/stencil and colour written
};
const char* fateName(FragmentFate f);

struct TracedTarget {
  int index = 0;  // colour target
  ColorFormat format = ColorFormat::RGBA8_UNORM;
  glm::vec4 before{0.0f}, after{0.0f};  // decoded (integers as values)
  // Per channel: ' ' none, 's' saturated to the format's range, 'w' wrapped
  // (integer targets under IntegerOverflow::Wrap), 'o' overflowed to
  // infinity (half and float), '-' masked off.
  std::array<char, 4> flags{' ', ' ', ' ', ' '};
};

struct TracedFragment {
  std::string pass;
  int light = -1;          // the light whose V the pass computes; -1: the frame's passes
  std::string object;      // the scene object the draw drew; empty: several or none
  int draw = 0;            // device draw index (every draw of the device counts)
  uint32_t primitive = 0;  // input triangle of that draw
  bool front_facing = true;
  float z = 0.0f;  // interpolated window depth (after bias and clamp)
  FragmentFate fate = FragmentFate::Written;
  bool has_depth_stencil = false;
  uint32_t depth_before = 0, depth_after = 0;  // depth keys
  uint8_t stencil_before = 0, stencil_after = 0;
  bool shaded = false;
  int outputs = 0;  // colour outputs of the program
  std::array<glm::vec4, kMaxColorTargets> color{};
  std::array<glm::ivec4, kMaxColorTargets> icolor{};
  std::vector<TracedTarget> targets;  // written targets (fate Written)
};

class PixelTrace {
 public:
  PixelTrace(int x, int y) : x_(x), y_(y) {}
  int x() const { return x_; }
  int y() const { return y_; }

  // The pass name recorded with the next fragments.
  void setPass(std::string pass) { pass_ = std::move(pass); }
  const std::string& pass() const { return pass_; }
  // The light recorded with the next fragments (-1: none).
  void setLight(int light) { light_ = light; }
  int light() const { return light_; }
  // The object the next draws draw (set by the pass's per-object loop; empty
  // for draws of merged geometry), bound to each draw as the device prepares
  // it, so a batched draw keeps its own.
  void setObject(std::string object) { object_ = std::move(object); }
  void bindDraw(int draw) {
    if (draw >= static_cast<int>(draw_objects_.size())) draw_objects_.resize(draw + 1);
    draw_objects_[draw] = object_;
  }
  const std::string& objectOf(int draw) const {
    static const std::string none;
    return draw < static_cast<int>(draw_objects_.size()) ? draw_objects_[draw] : none;
  }

  void record(TracedFragment f) { fragments_.push_back(std::move(f)); }
  const std::vector<TracedFragment>& fragments() const { return fragments_; }

  // A readable table, one fragment per line.
  std::string table() const;

 private:
  int x_, y_;
  std::string pass_;
  int light_ = -1;
  std::string object_;
  std::vector<std::string> draw_objects_;  // by device draw index
  std::vector<TracedFragment> fragments_;
};

}  // namespace raster
