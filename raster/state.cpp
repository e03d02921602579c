#include "raster/state.hpp"

#include <cmath>
#include <string>

#include "raster/error.hpp"
#include "raster/limits.hpp"

namespace raster {
namespace {

// The message is built only for a state that fails: a draw validates its
// state every time, and dcs08 makes a draw per half-wedge.
void require(bool ok, const char* field, const char* why) {
  if (!ok) throw InvalidArgument(std::string("invalid pipeline state: ") + field + ": " + why);
}

template <class E>
void requireEnum(E value, E last, const char* field, const char* part = "") {
  if (static_cast<unsigned>(value) <= static_cast<unsigned>(last)) return;
  throw InvalidArgument(std::string("invalid pipeline state: ") + field + part +
                        ": unknown enum value " + std::to_string(static_cast<unsigned>(value)));
}

void validateFace(const StencilFaceState& f, const char* which) {
  requireEnum(f.fail, StencilOp::DecrWrap, which, ".fail");
  requireEnum(f.depth_fail, StencilOp::DecrWrap, which, ".depth_fail");
  requireEnum(f.pass, StencilOp::DecrWrap, which, ".pass");
  requireEnum(f.func, CompareFunc::Always, which, ".func");
}

}  // namespace

void validateState(const PipelineState& s) {
  const Viewport& v = s.viewport;
  require(
      v.width >= 0 && v.height >= 0 && v.width <= kMaxSurfaceSize && v.height <= kMaxSurfaceSize,
      "viewport", "size must be in [0, 8192]");
  require(std::abs(v.x) <= kMaxSurfaceSize && std::abs(v.y) <= kMaxSurfaceSize, "viewport",
          "origin must be in [-8192, 8192]");
  require(std::isfinite(v.min_depth) && std::isfinite(v.max_depth) && v.min_depth >= 0.0f &&
              v.max_depth <= 1.0f,
          "viewport.depth", "depth range must be finite and inside [0, 1]");

  const RasterizerState& r = s.rasterizer;
  requireEnum(r.cull, CullMode::Back, "rasterizer.cull");
  requireEnum(r.front_face, FrontFace::Clockwise, "rasterizer.front_face");
  requireEnum(r.clip_depth, ClipDepth::ZeroToOne, "rasterizer.clip_depth");
  require(r.scissor.width >= 0 && r.scissor.height >= 0, "rasterizer.scissor",
          "size must be non-negative");
  require(std::isfinite(r.slope_scaled_depth_bias) && std::isfinite(r.depth_bias_clamp),
          "rasterizer.depth_bias", "slope scale and clamp must be finite");

  const DepthStencilState& d = s.depth_stencil;
  requireEnum(d.depth_func, CompareFunc::Always, "depth_stencil.depth_func");
  validateFace(d.front, "depth_stencil.front");
  validateFace(d.back, "depth_stencil.back");
  require(std::isfinite(d.depth_bounds_min) && std::isfinite(d.depth_bounds_max),
          "depth_stencil.depth_bounds", "bounds must be finite");
  for (uint8_t m : s.color_write_mask) {
    require(m <= 0xf, "color_write_mask", "only the four RGBA bits may be set");
  }
  for (const BlendState& b : s.blend) {
    requireEnum(b.color_op, BlendOp::Max, "blend.color_op");
    requireEnum(b.alpha_op, BlendOp::Max, "blend.alpha_op");
    requireEnum(b.src_color, BlendFactor::OneMinusConstantColor, "blend.src_color");
    requireEnum(b.dst_color, BlendFactor::OneMinusConstantColor, "blend.dst_color");
    requireEnum(b.src_alpha, BlendFactor::OneMinusConstantColor, "blend.src_alpha");
    requireEnum(b.dst_alpha, BlendFactor::OneMinusConstantColor, "blend.dst_alpha");
  }
  for (float k : s.blend_constant)
    require(std::isfinite(k), "blend_constant", "must be finite");
}

}  // namespace raster
