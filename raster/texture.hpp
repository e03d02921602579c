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

#include "raster/convert.hpp"
#include "raster/precision_model.hpp"
#include "raster/simd.hpp"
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
  // the image: (0, 0, 0, 0). The formats the techniques sample per fragment
  // (R32F V and totals, RGBA16F and RGBA32F positions, RGBA8 tables and packed targets,
  // R16 angle cubes, R16_SINT light intensities) are decoded here, inline, by the same rule as
  // decodeTexel: the general decode's calls and per-channel format switch
  // were a third of the shading pass and 8% of an ssv03 frame
  // (bench/README.md).
  glm::vec4 fetch(int i, int j, int face = 0) const {
    if (fast_ != FastFormat::None && static_cast<unsigned>(face) < faces_.size() &&
        static_cast<unsigned>(i) < static_cast<unsigned>(width_) &&
        static_cast<unsigned>(j) < static_cast<unsigned>(height_)) {
      return decodeFast(fast_, texelBytes(i, j, face));
    }
    return fetchDecoded(i, j, face);
  }
  // The red channel of texels i .. i + 7 of row j of face 0 as fetch
  // decodes them, for the formats passes read one texel a pixel of (R32F,
  // R16_SINT, depth): true when the format is one of them and all eight lie
  // in the image.
  bool fetchRedRow8(int i, int j, simd::f8& red) const {
    if (i < 0 || i > width_ - 8 || static_cast<unsigned>(j) >= static_cast<unsigned>(height_))
      return false;
    if (depth_ != nullptr) {
      if (stencil_) return false;
      const uint32_t* keys = depth_->depthKeys().data() + static_cast<size_t>(j) * width_ + i;
      red = depthsFromKeys(depth_->format(), simd::load<simd::u8>(keys));
      return true;
    }
    const uint8_t* p = texelBytes(i, j, 0);
    if (p == nullptr) return false;
    if (fast_ == FastFormat::R32F) {
      red = simd::load<simd::f8>(p);
      return true;
    }
    if (fast_ == FastFormat::R16_SINT) {  // int16 to float is exact
      typedef int16_t s16x8 __attribute__((vector_size(16)));
      red = __builtin_convertvector(simd::load<s16x8>(p), simd::f8);
      return true;
    }
    return false;
  }
  // Texels i .. i + 7 of row j of face 0, all four channels as fetch decodes
  // them, for RGBA8 (each byte / 255, one division a lane as decodeFast's)
  // and R32F ((v, 0, 0, 1)): true when the format is one of them and all
  // eight lie in the image.
  bool fetchRow8(int i, int j, std::array<simd::f8, 4>& rgba) const {
    if (depth_ != nullptr || i < 0 || i > width_ - 8 ||
        static_cast<unsigned>(j) >= static_cast<unsigned>(height_)) {
      return false;
    }
    const uint8_t* p = texelBytes(i, j, 0);
    if (p == nullptr) return false;
    if (fast_ == FastFormat::RGBA8) {
      const simd::u8 texels = simd::load<simd::u8>(p);
      for (int c = 0; c < 4; ++c) {
        const simd::u8 byte = (texels >> (8 * c)) & 0xffu;
        rgba[c] = __builtin_convertvector(reinterpret_cast<simd::i8>(byte), simd::f8) /
                  simd::splat<simd::f8>(255.0f);
      }
      return true;
    }
    if (fast_ == FastFormat::R32F) {
      rgba = {simd::load<simd::f8>(p), simd::f8{}, simd::f8{}, simd::splat<simd::f8>(1.0f)};
      return true;
    }
    return false;
  }
  // The same with UNORM texels decoded by the model's rule (what sampling does).
  glm::vec4 fetch(int i, int j, int face, const PrecisionModel& model) const {
    return model.unorm_decode == UnormDecode::Divide ? fetch(i, j, face)
                                                     : fetchByModel(i, j, face, model);
  }
  // An 8-bit UNORM colour texture (RGBA8, R8): the raw bytes of texel (i, j),
  // clamped into the image (the fixed-point filter reads them); else nullptr.
  const uint8_t* unorm8Texel(int i, int j, int face) const;
  int channels() const;  // the format's channels (depth, stencil: 1)
  // The colour surface a face views now; nullptr for depth and stencil
  // textures (the row form of sampling reads the surface itself).
  const ColorSurface* colorFace(int face) const { return faces_[face]; }

 private:
  TextureKind kind_ = TextureKind::Tex2D;
  int width_ = 0, height_ = 0;
  std::array<const ColorSurface*, 6> faces_{};
  const DepthStencilSurface* depth_ = nullptr;
  // The formats fetch decodes inline; None: every other format, and depth
  // and stencil textures.
  enum class FastFormat : uint8_t { None, R32F, RGBA32F, RGBA16F, RGBA8, R16, R16_SINT };
  bool stencil_ = false;  // depth_'s stencil plane rather than its depth
  FastFormat fast_ = FastFormat::None;
  uint8_t texel_bytes_ = 0;  // fast_'s bytes a texel

  void setFaces(const std::array<const ColorSurface*, 6>& faces);
  // The surface is read through faces_ at each fetch, not through a pointer
  // kept at construction: a pass may assign a new surface to the object a
  // texture views.
  const uint8_t* texelBytes(int i, int j, int face) const {
    const ColorSurface* s = faces_[face];
    return s == nullptr ? nullptr
                        : s->row(j) + static_cast<size_t>(texel_bytes_) * static_cast<size_t>(i);
  }
  // A texel of a fast format (p non-null) by decodeTexel's rule with UNORM
  // by division; p null (a missing face): (0, 0, 0, 0).
  static glm::vec4 decodeFast(FastFormat f, const uint8_t* p) {
    if (p == nullptr) return glm::vec4(0.0f);
    switch (f) {
      case FastFormat::R32F: {
        float v = 0.0f;
        std::memcpy(&v, p, 4);
        return {v, 0.0f, 0.0f, 1.0f};
      }
      case FastFormat::RGBA32F: {
        std::array<float, 4> v{};
        std::memcpy(v.data(), p, 16);
        return {v[0], v[1], v[2], v[3]};
      }
      case FastFormat::RGBA16F: {
        std::array<uint16_t, 4> h{};
        std::memcpy(h.data(), p, 8);
        return {floatFromHalf(h[0]), floatFromHalf(h[1]), floatFromHalf(h[2]), floatFromHalf(h[3])};
      }
      case FastFormat::RGBA8: {  // one vector division: each lane the scalar quotient
        simd::b4 bytes;
        std::memcpy(&bytes, p, 4);
        const simd::f4 v = __builtin_convertvector(bytes, simd::f4) / simd::splat<simd::f4>(255.0f);
        return {v[0], v[1], v[2], v[3]};
      }
      case FastFormat::R16: {
        uint16_t v = 0;
        std::memcpy(&v, p, 2);
        return {static_cast<float>(v) / 65535.0f, 0.0f, 0.0f, 1.0f};
      }
      case FastFormat::R16_SINT: {  // decodeTexel: the integer as a float
        int16_t v = 0;
        std::memcpy(&v, p, 2);
        return {static_cast<float>(v), 0.0f, 0.0f, 1.0f};
      }
      case FastFormat::None:
        break;
    }
    return glm::vec4(0.0f);
  }
  glm::vec4 fetchDecoded(int i, int j, int face) const;
  glm::vec4 fetchByModel(int i, int j, int face, const PrecisionModel& model) const;
};

// The fixed-point texel coordinate of the bilinear rule: u - 1/2 in units of
// 2^-bits, rounded to nearest even (exact in double for |u| < 2^40); NaN,
// infinities and results outside int64_t give -2^63.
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
