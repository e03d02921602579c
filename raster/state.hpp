// Pipeline state of one draw: viewport, rasterizer, depth, stencil and
// depth-bounds state. Plain zero-initialisable structs that compare byte for
// byte; validateState() checks every enum and range once per draw.
// Conventions (OpenGL's, stated once): clip space is right-handed with +y up;
// window space has its origin at the top-left pixel corner, +y down, pixel
// (i, j) sampled at (i + 0.5, j + 0.5). Front faces are counter-clockwise as
// seen in normalised device coordinates (+y up), as glFrontFace(GL_CCW).
#pragma once

#include <array>
#include <cstdint>

#include "raster/blend.hpp"

namespace raster {

enum class CompareFunc : uint8_t {
  Never,
  Less,
  Equal,
  LessEqual,
  Greater,
  NotEqual,
  GreaterEqual,
  Always
};

enum class StencilOp : uint8_t {
  Keep,
  Zero,
  Replace,
  IncrSat,
  DecrSat,
  Invert,
  IncrWrap,
  DecrWrap
};

enum class CullMode : uint8_t { None, Front, Back };

enum class FrontFace : uint8_t { CounterClockwise, Clockwise };

// Clip-space depth convention: GL's z in [-w, w] or D3D/Vulkan's z in [0, w].
enum class ClipDepth : uint8_t { NegativeOneToOne, ZeroToOne };

struct Viewport {
  int x = 0, y = 0;                          // top-left corner, in pixels
  int width = 0, height = 0;                 // in pixels; 0 means "the whole framebuffer"
  float min_depth = 0.0f, max_depth = 1.0f;  // glDepthRange
  bool operator==(const Viewport&) const = default;
};

struct ScissorRect {
  int x = 0, y = 0, width = 0, height = 0;  // top-left origin
  bool operator==(const ScissorRect&) const = default;
};

struct RasterizerState {
  CullMode cull = CullMode::None;
  FrontFace front_face = FrontFace::CounterClockwise;
  ClipDepth clip_depth = ClipDepth::NegativeOneToOne;
  bool scissor_enable = false;
  ScissorRect scissor{};
  // D3D11 depth bias (functional spec 15.10): constant units, slope scale, clamp.
  int32_t depth_bias = 0;
  float slope_scaled_depth_bias = 0.0f;
  float depth_bias_clamp = 0.0f;
  // Depth clamp: no near/far clipping, window depth clamped to the depth range.
  bool depth_clamp = false;
  bool operator==(const RasterizerState&) const = default;
};

struct StencilFaceState {
  StencilOp fail = StencilOp::Keep;        // stencil test failed
  StencilOp depth_fail = StencilOp::Keep;  // stencil passed, depth failed
  StencilOp pass = StencilOp::Keep;        // both passed
  CompareFunc func = CompareFunc::Always;
  uint8_t ref = 0;
  uint8_t read_mask = 0xff;
  uint8_t write_mask = 0xff;
  bool operator==(const StencilFaceState&) const = default;
};

struct DepthStencilState {
  bool depth_test = false;
  bool depth_write = false;
  CompareFunc depth_func = CompareFunc::Less;
  bool stencil_test = false;
  StencilFaceState front{};
  StencilFaceState back{};
  // EXT_depth_bounds_test: the *stored* depth must lie in [min, max].
  bool depth_bounds_test = false;
  float depth_bounds_min = 0.0f, depth_bounds_max = 1.0f;
  // Hierarchical depth: reject a whole 8x8 block against its stored depth
  // bounds where that cannot change a result (z-max culling, Morein 2000).
  // Invisible in the output; off only to measure what it saves.
  bool hierarchical_depth = true;
  bool operator==(const DepthStencilState&) const = default;
};

struct PipelineState {
  Viewport viewport{};
  RasterizerState rasterizer{};
  DepthStencilState depth_stencil{};
  uint8_t color_write_mask[8] = {0xf, 0xf, 0xf, 0xf, 0xf, 0xf, 0xf, 0xf};  // RGBA bits per target
  std::array<BlendState, 8> blend{};                                       // per target
  std::array<float, 4> blend_constant{};
  bool operator==(const PipelineState&) const = default;
};

// Throws InvalidArgument naming the first field that is out of range.
void validateState(const PipelineState& state);

}  // namespace raster
