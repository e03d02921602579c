// The fragment-program interface. A fragment program is a plain struct with
// a static `traits` member and a const operator(); the rasterizer's inner loop
// is instantiated per program and reads the traits with `if constexpr`, so
// there is no virtual call per fragment and no interpolation of varyings the
// program does not read. Vertex programs return VertexOutput<N>.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>
#include <glm/vec4.hpp>

#include "raster/limits.hpp"

namespace raster {

struct FragmentTraits {
  int varyings = 0;           // how many varyings the program reads
  int color_targets = 0;      // outputs 0 .. color_targets-1
  bool writes_depth = false;  // program replaces the interpolated depth
  bool may_discard = false;   // program may set FragmentOutput::discard
  // False: the program never reads FragmentInput::z (FragmentLanes::z), so
  // its draws interpolate depth only for the depth test's keys (and a traced
  // pixel's history, whose block's inputs then carry it); elsewhere the
  // input holds 0.
  bool reads_depth = true;
};

template <int N>
struct VertexOutput {
  glm::vec4 position{};  // clip space
  std::array<float, N> varyings{};
};

struct PrecisionModel;

// A program that samples textures returns them from `sampledTextures() const`
// (a range of const Texture*, nulls skipped), built from the named members it
// samples through, so the list cannot fall out of step with them: the draw
// refuses to render into any surface one of them reads (a pass that reads
// and writes one surface must ping-pong).
template <int N>
struct FragmentInput {
  const PrecisionModel* model = nullptr;  // the device's, for sampling (texture.hpp)
  int x = 0, y = 0;  // pixel, top-left origin; the sample is at (x + 0.5, y + 0.5)
  float z = 0.0f;    // window depth after bias and clamp
  bool front_facing = true;
  // The input triangle's index in its draw (GL's gl_PrimitiveID): a clipped
  // triangle's pieces keep their source's index.
  uint32_t primitive = 0;
  std::array<float, N> varyings{};  // perspective-correct
};

template <int T>
struct FragmentOutput {
  std::array<glm::vec4, T> color{};    // float, UNORM and half targets
  std::array<glm::ivec4, T> icolor{};  // integer targets (R16_SINT, R32_UINT): .x
  float depth = 0.0f;                  // read only when traits.writes_depth
  bool discard = false;                // read only when traits.may_discard
};

template <class FS>
concept FragmentProgram = requires(const FS& fs, const FragmentInput<FS::traits.varyings>& in,
                                   FragmentOutput<FS::traits.color_targets>& out) {
  { FS::traits } -> std::convertible_to<FragmentTraits>;
  fs(in, out);
}
&&FS::traits.varyings >= 0 && FS::traits.varyings <= kMaxVaryings&& FS::traits.color_targets >= 0 &&
    FS::traits.color_targets <= kMaxColorTargets;

// A program that only lets depth and stencil happen (colour writes off).
struct NullFragment {
  static constexpr FragmentTraits traits{.reads_depth = false};
  void operator()(const FragmentInput<0>&, FragmentOutput<0>&) const {}
};

}  // namespace raster
