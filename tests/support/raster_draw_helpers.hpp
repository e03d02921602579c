// Small helpers the raster tests share: a framebuffer with colour, depth and
// stencil, and one-line draws of window-space or clip-space triangles.
#pragma once

#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "raster/device.hpp"
#include "shaders_cpp/basic.hpp"
#include "tests/support/random_triangles.hpp"

namespace testing_support {

struct Target {
  Target(int w, int h, raster::DepthFormat format = raster::DepthFormat::D24_UNORM_S8_UINT)
      : width(w), height(h), color(w, h), ds(w, h, format) {
    color.clear({0, 0, 0, 0});
    ds.clear(1.0f, 0);
    fb.color[0] = &color;
    fb.depth_stencil = &ds;
  }
  int width, height;
  raster::ColorSurface color;
  raster::DepthStencilSurface ds;
  raster::Framebuffer fb;
};

// Triangles of flat per-vertex colour, as both our device and the OsMesa
// peer draw them (the blend cross-checks).
struct ColoredQuads {
  std::vector<glm::vec4> clip, color;
  std::vector<uint32_t> indices;
};

// One draw of `q` into `target` with InterpolatedColor.
inline void drawColoredQuads(raster::Device& d, raster::ColorSurface& target,
                             const raster::PipelineState& s, const ColoredQuads& q) {
  raster::Framebuffer fb;
  fb.color[0] = &target;
  std::vector<shaders::ColoredVertex> v;
  for (size_t i = 0; i < q.clip.size(); ++i)
    v.push_back({q.clip[i], q.color[i]});
  d.draw(fb, s, std::span<const shaders::ColoredVertex>(v), std::span<const uint32_t>(q.indices),
         shaders::ColoredVertexProgram{}, shaders::InterpolatedColor{});
}

// Stencil INCR_WRAP on both faces, no depth test: the stencil is a coverage count.
inline raster::PipelineState coverageCountState() {
  raster::PipelineState s;
  s.depth_stencil.stencil_test = true;
  s.depth_stencil.front.pass = raster::StencilOp::IncrWrap;
  s.depth_stencil.back.pass = raster::StencilOp::IncrWrap;
  return s;
}

inline raster::DrawCounters drawClip(raster::Device& device, Target& t,
                                     const raster::PipelineState& s,
                                     std::span<const glm::vec4> clip,
                                     std::span<const uint32_t> indices) {
  return device.draw(t.fb, s, clip, indices, shaders::ClipPositionVertex{}, raster::NullFragment{});
}

// Triangles given in window coordinates (top-left origin), z = 0.5, w = 1.
inline raster::DrawCounters drawWindow(raster::Device& device, Target& t,
                                       const raster::PipelineState& s,
                                       const std::vector<glm::vec2>& window) {
  std::vector<glm::vec4> clip;
  std::vector<uint32_t> idx;
  for (const glm::vec2& p : window) {
    idx.push_back(static_cast<uint32_t>(clip.size()));
    clip.push_back(windowToClip(p, 0.0f, 1.0f, t.width, t.height));
  }
  return drawClip(device, t, s, clip, idx);
}

}  // namespace testing_support
