// Basic vertex and fragment programs: clip-space pass-through, constant and
// interpolated colour. The building blocks of depth prepasses, stencil passes
// and the tests; the algorithms' own programs live in their own headers.
#pragma once

#include <vector>

#include <glm/vec4.hpp>

#include "raster/fragment.hpp"
#include "raster/fragment_lanes.hpp"

namespace shaders {

// Vertex input already in clip space (the CPU transformed it).
struct ClipPositionVertex {
  raster::VertexOutput<0> operator()(const glm::vec4& clip) const { return {clip, {}}; }
};

struct ColoredVertex {
  glm::vec4 clip;
  glm::vec4 color;
};

struct ColoredVertexProgram {
  raster::VertexOutput<4> operator()(const ColoredVertex& v) const {
    return {v.clip, {v.color.r, v.color.g, v.color.b, v.color.a}};
  }
};

struct ConstantColor {
  static constexpr raster::FragmentTraits traits{.color_targets = 1, .reads_depth = false};
  glm::vec4 color{1.0f};
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<1>& out) const {
    out.color[0] = color;
  }
  // The row form: the same bits in every lane (splat keeps -0).
  void operator()(const raster::FragmentLanes<0>&, raster::FragmentLanesOutput<1>& out) const {
    for (int c = 0; c < 4; ++c)
      out.color[0][c] = raster::simd::splat<raster::simd::f8>(color[c]);
  }
};

struct InterpolatedColor {
  static constexpr raster::FragmentTraits traits{.varyings = 4, .color_targets = 1};
  void operator()(const raster::FragmentInput<4>& in, raster::FragmentOutput<1>& out) const {
    out.color[0] = glm::vec4(in.varyings[0], in.varyings[1], in.varyings[2], in.varyings[3]);
  }
};

}  // namespace shaders

namespace shaders {

// Two triangles covering the whole viewport, in clip space at z = 0.
inline const std::vector<glm::vec4>& fullScreenQuad() {
  static const std::vector<glm::vec4> quad = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1},
                                              {-1, -1, 0, 1}, {1, 1, 0, 1},  {-1, 1, 0, 1}};
  return quad;
}

// A constant integer into an integer target (object ids, counters).
struct ConstantInteger {
  static constexpr raster::FragmentTraits traits{.color_targets = 1};
  int value = 0;
  void operator()(const raster::FragmentInput<0>&, raster::FragmentOutput<1>& out) const {
    out.icolor[0] = glm::ivec4(value, 0, 0, 0);
  }
};

// The object's id (the draw's constant) and the triangle's index in the draw
// (gl_PrimitiveID) into two integer targets: which triangle each pixel shows.
struct ObjectAndPrimitive {
  static constexpr raster::FragmentTraits traits{.color_targets = 2};
  int object = 0;
  void operator()(const raster::FragmentInput<0>& in, raster::FragmentOutput<2>& out) const {
    out.icolor[0] = glm::ivec4(object, 0, 0, 0);
    out.icolor[1] = glm::ivec4(static_cast<int>(in.primitive), 0, 0, 0);
  }
};

}  // namespace shaders
