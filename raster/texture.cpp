#include "raster/texture.hpp"

#include <string>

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
  t.faces_[0] = &s;
  return t;
}

Texture Texture::tex2D(const ColorSurface& s) {
  Texture t;
  t.kind_ = TextureKind::Tex2D;
  t.width_ = s.width(), t.height_ = s.height();
  t.faces_[0] = &s;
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
  t.faces_ = faces;
  return t;
}

bool Texture::reads(const void* surface) const {
  if (surface == nullptr) return false;
  if (depth_ == surface) return true;
  for (const ColorSurface* f : faces_) {
    if (f == surface) return true;
  }
  return false;
}

glm::vec4 Texture::fetch(int i, int j, int face) const {
  if (i < 0 || j < 0 || i >= width_ || j >= height_ || face < 0 ||
      face >= (kind_ == TextureKind::Cube ? 6 : 1)) {
    return glm::vec4(0.0f);
  }
  if (depth_ != nullptr && stencil_)
    return {static_cast<float>(depth_->stencilAt(i, j)), 0.0f, 0.0f, 1.0f};
  if (depth_ != nullptr) return {depth_->depthAt(i, j), 0.0f, 0.0f, 1.0f};
  return faces_[face]->texel(i, j);
}

int64_t subtexelCoordinate(double u, int bits) {
  return static_cast<int64_t>(std::nearbyint((u - 0.5) * static_cast<double>(int64_t{1} << bits)));
}

namespace {

int wrapIndex(int64_t i, int n, Wrap w) {
  if (w == Wrap::Repeat) {
    int64_t r = i % n;
    return static_cast<int>(r < 0 ? r + n : r);
  }
  return static_cast<int>(i < 0 ? 0 : (i >= n ? n - 1 : i));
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
    return tex.fetch(i, j, face);
  }
  const int bits = m.subtexel_bits;
  const int64_t cu = subtexelCoordinate(u, bits), cv = subtexelCoordinate(v, bits);
  const int64_t mask = (int64_t{1} << bits) - 1;
  const float scale = 1.0f / static_cast<float>(int64_t{1} << bits);
  const float a = static_cast<float>(cu & mask) * scale,
              b = one_d ? 0.0f : static_cast<float>(cv & mask) * scale;
  const int64_t i0 = cu >> bits, j0 = one_d ? 0 : cv >> bits;
  const int x0 = wrapIndex(i0, w, sm.wrap_s), x1 = wrapIndex(i0 + 1, w, sm.wrap_s);
  const int y0 = wrapIndex(j0, h, sm.wrap_t), y1 = wrapIndex(j0 + 1, h, sm.wrap_t);
  const float w00 = (1.0f - a) * (1.0f - b), w10 = a * (1.0f - b), w01 = (1.0f - a) * b,
              w11 = a * b;
  const glm::vec4 t00 = tex.fetch(x0, y0, face), t10 = tex.fetch(x1, y0, face);
  const glm::vec4 t01 = tex.fetch(x0, y1, face), t11 = tex.fetch(x1, y1, face);
  glm::vec4 r;
  for (int c = 0; c < 4; ++c)
    r[c] = ((t00[c] * w00 + t10[c] * w10) + t01[c] * w01) + t11[c] * w11;
  return r;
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
