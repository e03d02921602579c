// Textures and samplers: views over colour (or depth) surfaces, so any target
// a pass rendered can be sampled by a later pass. 1D, 2D, rectangle
// (unnormalised coordinates) and cube maps; nearest and bilinear filtering
// with the precision model's sub-texel bits (weights quantized as GPUs
// quantize them); clamp-to-edge and repeat; integer texel fetch; cube-face
// selection by the GL rule (docs/precision.md, "Textures"). Texel (i, j) is
// row j as stored (row 0 first) and lies at s = (i + 1/2) / W, t = (j + 1/2) / H.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/precision_model.hpp"
#include "raster/surface.hpp"

namespace raster {

enum class TextureKind : uint8_t { Tex1D, Tex2D, Rectangle, Cube };
enum class Filter : uint8_t { Nearest, Bilinear };
enum class Wrap : uint8_t { ClampToEdge, Repeat };

struct SamplerState {
  Filter filter = Filter::Nearest;
  Wrap wrap_s = Wrap::ClampToEdge, wrap_t = Wrap::ClampToEdge;
  bool operator==(const SamplerState&) const = default;
};

class Texture {
 public:
  static Texture tex1D(const ColorSurface& s);  // height must be 1
  static Texture tex2D(const ColorSurface& s);
  static Texture rectangle(const ColorSurface& s);       // coordinates in texels
  static Texture depth2D(const DepthStencilSurface& s);  // depth as R, (d, 0, 0, 1)
  // The stencil plane as an unsigned integer texture (ARB_stencil_texturing):
  // (s, 0, 0, 1) with s the stored byte as a float; fetch it, never filter it.
  static Texture stencil2D(const DepthStencilSurface& s);
  // Faces +X, -X, +Y, -Y, +Z, -Z: square, one size, one format.
  static Texture cube(const std::array<const ColorSurface*, 6>& faces);

  TextureKind kind() const { return kind_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // True when the texture reads this surface (the draw refuses to render into it).
  bool reads(const void* surface) const;

  // Texel (i, j) of a face, decoded (texel.hpp; UNORM by division); outside
  // the image: (0, 0, 0, 0). An R32F face-0 texel is read here, inline: it
  // is every shading pass's V fetch, where the general decode's calls and
  // format switch were a third of the pass (bench/README.md, frame/shade).
  glm::vec4 fetch(int i, int j, int face = 0) const {
    if (r32f_ != nullptr && face == 0 && static_cast<unsigned>(i) < static_cast<unsigned>(width_) &&
        static_cast<unsigned>(j) < static_cast<unsigned>(height_)) {
      float v = 0.0f;
      std::memcpy(&v, r32f_ + 4 * (static_cast<size_t>(j) * static_cast<size_t>(width_) + i), 4);
      return {v, 0.0f, 0.0f, 1.0f};
    }
    return fetchDecoded(i, j, face);
  }
  // Texels i .. i + n - 1 of row j of an R32F face 0, when they all lie in
  // the image: their bytes as stored, 4 a texel (what fetch reads); else nullptr.
  const uint8_t* r32fSpan(int i, int j, int n) const {
    if (r32f_ == nullptr || i < 0 || n < 0 || i > width_ - n ||
        static_cast<unsigned>(j) >= static_cast<unsigned>(height_)) {
      return nullptr;
    }
    return r32f_ + 4 * (static_cast<size_t>(j) * static_cast<size_t>(width_) + i);
  }
  // The same with UNORM texels decoded by the model's rule (what sampling does).
  glm::vec4 fetch(int i, int j, int face, const PrecisionModel& model) const;
  // An 8-bit UNORM colour texture (RGBA8, R8): the raw bytes of texel (i, j),
  // clamped into the image (the fixed-point filter reads them); else nullptr.
  const uint8_t* unorm8Texel(int i, int j, int face) const;
  int channels() const;  // the format's channels (depth, stencil: 1)

 private:
  TextureKind kind_ = TextureKind::Tex2D;
  int width_ = 0, height_ = 0;
  std::array<const ColorSurface*, 6> faces_{};
  const DepthStencilSurface* depth_ = nullptr;
  bool stencil_ = false;           // depth_'s stencil plane rather than its depth
  const uint8_t* r32f_ = nullptr;  // face 0's bytes when it is R32F (rows of width_ floats)

  glm::vec4 fetchDecoded(int i, int j, int face) const;
};

// The fixed-point texel coordinate of the bilinear rule: u - 1/2 in units of
// 2^-bits, rounded to nearest even (exact in double for |u| < 2^40).
int64_t subtexelCoordinate(double u, int bits);

// Sampling. s, t are normalised for 1D, 2D and cube faces, texels for
// rectangles; UNORM texels decode by the model's unorm_decode. Nearest: texel
// floor(fl(s W)). Bilinear, by the model's filters (precision_model.hpp):
// WeightedSum: c = subtexelCoordinate(fl(s W), b), i0 = c >> b,
// a = (c & (2^b - 1)) / 2^b, and likewise for t; the four texels weighted
// (1-a)(1-b), a(1-b), (1-a)b, ab (exact in float) and summed in that order.
// FixedPoint8 (8-bit UNORM): c as above with b = 8, lerp8(w, p, q) =
// p + ((w (q - p) + 128) >> 8) on the bytes, rows along x then y, decoded.
// FusedLerp: u = max(min(fl(s W), W) - 1/2, 0), i0 = floor(u), a = u - i0,
// lerp(a, p, q) = fma(a, q - p, p), rows along x then y.
glm::vec4 sample(const Texture& tex, const SamplerState& sampler, const PrecisionModel& model,
                 float s, float t = 0.5f);

// GL cube-map face selection (GL 4.6, 8.13): the major axis is the largest
// |r| component, ties broken x before y before z; face coordinates from the
// GL table, s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2.
struct CubeCoord {
  int face;  // 0..5: +X, -X, +Y, -Y, +Z, -Z
  float s, t;
};
CubeCoord cubeFace(const glm::vec3& r);
// The direction through the centre of texel (i, j) of a face of size x size
// texels: the face table inverted (a table builder's texel direction).
glm::dvec3 cubeTexelDirection(int face, int i, int j, int size);
glm::vec4 sampleCube(const Texture& tex, const SamplerState& sampler, const PrecisionModel& model,
                     const glm::vec3& r);

}  // namespace raster
