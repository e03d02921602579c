#include "raster/texture.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <utility>

#include "raster/error.hpp"
#include "raster/texel.hpp"

namespace raster {

Texture Texture::tex1D(const ColorSurface& s) {
  if (s.height() != 1)
    throw InvalidArgument("Texture::tex1D: surface height is " + std::to_string(s.height()) +
                          ", not 1");
  Texture t;
  t.kind_ = TextureKind::Tex1D;
  t.width_ = s.width(), t.height_ = 1;
  t.setFaces({&s});
  return t;
}

Texture Texture::tex2D(const ColorSurface& s) {
  Texture t;
  t.kind_ = TextureKind::Tex2D;
  t.width_ = s.width(), t.height_ = s.height();
  t.setFaces({&s});
  return t;
}

Texture Texture::rectangle(const ColorSurface& s) {
  Texture t = tex2D(s);
  t.kind_ = TextureKind::Rectangle;
  return t;
}

Texture Texture::depth2D(const DepthStencilSurface& s) {
  Texture t;
  t.kind_ = TextureKind::Tex2D;
  t.width_ = s.width(), t.height_ = s.height();
  t.depth_ = &s;
  return t;
}

Texture Texture::stencil2D(const DepthStencilSurface& s) {
  Texture t = depth2D(s);
  t.stencil_ = true;
  return t;
}

Texture Texture::cube(const std::array<const ColorSurface*, 6>& faces) {
  for (int f = 0; f < 6; ++f) {
    const ColorSurface* s = faces[f];
    if (s == nullptr)
      throw InvalidArgument("Texture::cube: face " + std::to_string(f) + " is missing");
    if (s->width() != s->height() || s->width() != faces[0]->width() ||
        s->format() != faces[0]->format()) {
      throw InvalidArgument("Texture::cube: face " + std::to_string(f) +
                            " is not square, or differs from face 0 in size or format");
    }
  }
  Texture t;
  t.kind_ = TextureKind::Cube;
  t.width_ = t.height_ = faces[0]->width();
  t.setFaces(faces);
  return t;
}

void Texture::setFaces(const std::array<const ColorSurface*, 6>& faces) {
  constexpr std::pair<ColorFormat, FastFormat> kFast[] = {
      {ColorFormat::R32F, FastFormat::R32F},       {ColorFormat::RGBA32F, FastFormat::RGBA32F},
      {ColorFormat::RGBA16F, FastFormat::RGBA16F}, {ColorFormat::RGBA8_UNORM, FastFormat::RGBA8},
      {ColorFormat::R16_UNORM, FastFormat::R16},   {ColorFormat::R16_SINT, FastFormat::R16_SINT}};
  faces_ = faces;
  const ColorFormat format = faces[0]->format();
  for (const auto& [color_format, fast] : kFast) {
    if (color_format == format) fast_ = fast;
  }
  texel_bytes_ = static_cast<uint8_t>(bytesPerPixel(format));
}

bool Texture::reads(const void* surface) const {
  if (surface == nullptr) return false;
  if (depth_ == surface) return true;
  for (const ColorSurface* f : faces_) {
    if (f == surface) return true;
  }
  return false;
}

glm::vec4 Texture::fetchDecoded(int i, int j, int face) const {
  if (i < 0 || j < 0 || i >= width_ || j >= height_ || face < 0 ||
      face >= (kind_ == TextureKind::Cube ? 6 : 1)) {
    return glm::vec4(0.0f);
  }
  if (depth_ != nullptr && stencil_)
    return {static_cast<float>(depth_->stencilAt(i, j)), 0.0f, 0.0f, 1.0f};
  if (depth_ != nullptr) return {depth_->depthAt(i, j), 0.0f, 0.0f, 1.0f};
  return faces_[face]->texel(i, j);
}

glm::vec4 Texture::fetchByModel(int i, int j, int face, const PrecisionModel& model) const {
  if (depth_ != nullptr || i < 0 || j < 0 || i >= width_ || j >= height_ || face < 0 ||
      face >= (kind_ == TextureKind::Cube ? 6 : 1)) {
    return fetch(i, j, face);
  }
  const ColorSurface& s = *faces_[face];
  return decodeTexel(s.format(), s.row(j) + static_cast<size_t>(i) * bytesPerPixel(s.format()),
                     model.unorm_decode);
}

const uint8_t* Texture::unorm8Texel(int i, int j, int face) const {
  if (depth_ != nullptr) return nullptr;
  const ColorSurface& s = *faces_[face];
  if (s.format() != ColorFormat::RGBA8_UNORM && s.format() != ColorFormat::R8_UNORM) return nullptr;
  i = std::clamp(i, 0, width_ - 1);
  j = std::clamp(j, 0, height_ - 1);
  return s.row(j) + static_cast<size_t>(i) * bytesPerPixel(s.format());
}

int Texture::channels() const {
  return depth_ != nullptr ? 1 : formatInfo(faces_[0]->format()).channels;
}

int64_t subtexelCoordinate(double u, int bits) {
  const double c = std::nearbyint((u - 0.5) * static_cast<double>(int64_t{1} << bits));
  // Converting NaN or a value outside int64_t is undefined in C++; x86's
  // conversion answers the "integer indefinite" -2^63 there, which every
  // build so far has produced, so the rule spells that answer out.
  constexpr double kLimit = 9223372036854775808.0;  // 2^63
  if (!(c >= -kLimit && c < kLimit)) return std::numeric_limits<int64_t>::min();
  return static_cast<int64_t>(c);
}

namespace {

int wrapIndex(int64_t i, int n, Wrap w) {
  if (w == Wrap::Repeat) {
    int64_t r = i % n;
    return static_cast<int>(r < 0 ? r + n : r);
  }
  return static_cast<int>(i < 0 ? 0 : (i >= n ? n - 1 : i));
}

// llvmpipe's AoS lerp of two bytes by an 8-bit weight (w / 256), rounded:
// pmulhrsw(w, (q - p) << 7) is (w (q - p) + 128) >> 8, the shift flooring.
int lerp8(int w, int p, int q) {
  return p + ((w * (q - p) + 128) >> 8);
}

struct Taps {
  int x0, x1, y0, y1;
};

Taps tapsOf(int64_t i0, int64_t j0, int w, int h, const SamplerState& sm) {
  return {wrapIndex(i0, w, sm.wrap_s), wrapIndex(i0 + 1, w, sm.wrap_s), wrapIndex(j0, h, sm.wrap_t),
          wrapIndex(j0 + 1, h, sm.wrap_t)};
}

// Unorm8Filter::FixedPoint8: the bytes filtered in 8-bit integers, then decoded.
glm::vec4 bilinearFixed8(const Texture& tex, int face, const SamplerState& sm,
                         const PrecisionModel& m, float u, float v, bool one_d) {
  const int64_t cu = subtexelCoordinate(u, 8), cv = one_d ? 0 : subtexelCoordinate(v, 8);
  const int wu = static_cast<int>(cu & 255), wv = static_cast<int>(cv & 255);
  const Taps k = tapsOf(cu >> 8, one_d ? 0 : cv >> 8, tex.width(), tex.height(), sm);
  const uint8_t *t00 = tex.unorm8Texel(k.x0, k.y0, face), *t10 = tex.unorm8Texel(k.x1, k.y0, face);
  const uint8_t *t01 = tex.unorm8Texel(k.x0, k.y1, face), *t11 = tex.unorm8Texel(k.x1, k.y1, face);
  glm::vec4 r(0.0f, 0.0f, 0.0f, 1.0f);
  for (int c = 0; c < tex.channels(); ++c) {
    const int top = lerp8(wu, t00[c], t10[c]), bottom = lerp8(wu, t01[c], t11[c]);
    r[c] = floatFromUnorm(static_cast<uint32_t>(lerp8(wv, top, bottom)), 8, m.unorm_decode);
  }
  return r;
}

// FloatFilter::FusedLerp's coordinate along one axis of n texels: clamp to
// edge as lp_build_sample_wrap_linear clamps (min with n, NaN -> n; then
// - 1/2; then max with 0), repeat as u - 1/2; the weight unquantized.
float fusedCoordinate(float u, int n, Wrap wrap, int64_t& i0) {
  if (wrap == Wrap::ClampToEdge) {
    const auto fn = static_cast<float>(n);
    u = u < fn ? u : fn;
    u = u - 0.5f;
    u = u > 0.0f ? u : 0.0f;
  } else {
    u = u - 0.5f;
  }
  const float f = std::floor(u);
  i0 = static_cast<int64_t>(f);
  return u - f;
}

float fusedLerp(float a, float p, float q, Denormals d) {
  return applyDenormals(std::fma(a, applyDenormals(q - p, d), p), d);
}

glm::vec4 bilinearFused(const Texture& tex, int face, const SamplerState& sm,
                        const PrecisionModel& m, float u, float v, bool one_d) {
  int64_t i0 = 0, j0 = 0;
  const float a = fusedCoordinate(u, tex.width(), sm.wrap_s, i0);
  const float b = one_d ? 0.0f : fusedCoordinate(v, tex.height(), sm.wrap_t, j0);
  const Taps k = tapsOf(i0, j0, tex.width(), tex.height(), sm);
  const Denormals d = m.denormals;
  const auto texel = [&](int x, int y) {
    glm::vec4 t = tex.fetch(x, y, face, m);
    for (int c = 0; c < 4; ++c)
      t[c] = applyDenormals(t[c], d);
    return t;
  };
  const glm::vec4 t00 = texel(k.x0, k.y0), t10 = texel(k.x1, k.y0);
  const glm::vec4 t01 = texel(k.x0, k.y1), t11 = texel(k.x1, k.y1);
  glm::vec4 r;
  for (int c = 0; c < 4; ++c) {
    const float top = fusedLerp(a, t00[c], t10[c], d);
    r[c] = one_d ? top : fusedLerp(b, top, fusedLerp(a, t01[c], t11[c], d), d);
  }
  return r;
}

glm::vec4 bilinearWeighted(const Texture& tex, int face, const SamplerState& sm,
                           const PrecisionModel& m, float u, float v, bool one_d) {
  const int bits = m.subtexel_bits;
  const int64_t cu = subtexelCoordinate(u, bits), cv = subtexelCoordinate(v, bits);
  const int64_t mask = (int64_t{1} << bits) - 1;
  const float scale = 1.0f / static_cast<float>(int64_t{1} << bits);
  const float a = static_cast<float>(cu & mask) * scale,
              b = one_d ? 0.0f : static_cast<float>(cv & mask) * scale;
  const Taps k = tapsOf(cu >> bits, one_d ? 0 : cv >> bits, tex.width(), tex.height(), sm);
  const float w00 = (1.0f - a) * (1.0f - b), w10 = a * (1.0f - b), w01 = (1.0f - a) * b,
              w11 = a * b;
  const glm::vec4 t00 = tex.fetch(k.x0, k.y0, face, m), t10 = tex.fetch(k.x1, k.y0, face, m);
  const glm::vec4 t01 = tex.fetch(k.x0, k.y1, face, m), t11 = tex.fetch(k.x1, k.y1, face, m);
  glm::vec4 r;
  for (int c = 0; c < 4; ++c)
    r[c] = ((t00[c] * w00 + t10[c] * w10) + t01[c] * w01) + t11[c] * w11;
  return r;
}

glm::vec4 sampleFace(const Texture& tex, int face, const SamplerState& sm, const PrecisionModel& m,
                     float s, float t, bool normalized) {
  const int w = tex.width(), h = tex.height();
  const bool one_d = tex.kind() == TextureKind::Tex1D;
  const float u = normalized ? s * static_cast<float>(w) : s;
  const float v = one_d ? 0.5f : (normalized ? t * static_cast<float>(h) : t);
  if (sm.filter == Filter::Nearest) {
    const int i = wrapIndex(static_cast<int64_t>(std::floor(u)), w, sm.wrap_s);
    const int j = wrapIndex(static_cast<int64_t>(std::floor(v)), h, sm.wrap_t);
    return tex.fetch(i, j, face, m);
  }
  if (m.unorm8_filter == Unorm8Filter::FixedPoint8 && tex.unorm8Texel(0, 0, face) != nullptr)
    return bilinearFixed8(tex, face, sm, m, u, v, one_d);
  if (m.float_filter == FloatFilter::FusedLerp) return bilinearFused(tex, face, sm, m, u, v, one_d);
  return bilinearWeighted(tex, face, sm, m, u, v, one_d);
}

}  // namespace

glm::vec4 sample(const Texture& tex, const SamplerState& sampler, const PrecisionModel& model,
                 float s, float t) {
  if (tex.kind() == TextureKind::Cube)
    throw InvalidArgument("sample: a cube map is sampled with sampleCube");
  return sampleFace(tex, 0, sampler, model, s, t, tex.kind() != TextureKind::Rectangle);
}

glm::dvec3 cubeTexelDirection(int face, int i, int j, int size) {
  const double sc = 2.0 * (i + 0.5) / size - 1.0;
  const double tc = 2.0 * (j + 0.5) / size - 1.0;
  const glm::dvec3 dirs[6] = {{1, -tc, -sc}, {-1, -tc, sc}, {sc, 1, tc},
                              {sc, -1, -tc}, {sc, -tc, 1},  {-sc, -tc, -1}};
  return dirs[face];
}

CubeCoord cubeFace(const glm::vec3& r) {
  const float ax = std::fabs(r.x), ay = std::fabs(r.y), az = std::fabs(r.z);
  float sc, tc, ma;
  int face;
  if (ax >= ay && ax >= az) {
    face = r.x >= 0.0f ? 0 : 1;
    sc = r.x >= 0.0f ? -r.z : r.z;
    tc = -r.y;
    ma = ax;
  } else if (ay >= az) {
    face = r.y >= 0.0f ? 2 : 3;
    sc = r.x;
    tc = r.y >= 0.0f ? r.z : -r.z;
    ma = ay;
  } else {
    face = r.z >= 0.0f ? 4 : 5;
    sc = r.z >= 0.0f ? r.x : -r.x;
    tc = -r.y;
    ma = az;
  }
  return {face, 0.5f * (sc / ma + 1.0f), 0.5f * (tc / ma + 1.0f)};
}

glm::vec4 sampleCube(const Texture& tex, const SamplerState& sampler, const PrecisionModel& model,
                     const glm::vec3& r) {
  if (tex.kind() != TextureKind::Cube)
    throw InvalidArgument("sampleCube: the texture is not a cube map");
  const CubeCoord c = cubeFace(r);
  // Within a face, filtering clamps to the face's edge (no seamless filtering).
  SamplerState face_sampler = sampler;
  face_sampler.wrap_s = face_sampler.wrap_t = Wrap::ClampToEdge;
  return sampleFace(tex, c.face, face_sampler, model, c.s, c.t, true);
}

}  // namespace raster
