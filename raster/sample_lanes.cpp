#include "raster/sample_lanes.hpp"

#include <bit>
#include <cassert>
#include <cstdint>
#include <limits>

#include "raster/convert.hpp"
#include "raster/surface.hpp"
#include "raster/unorm8_lanes.hpp"

namespace raster {

namespace {

using simd::d4;
using simd::f8;
using simd::i8;
using simd::u8;

// Sixteen 16-bit lanes: the four channels of four texels.
typedef uint16_t w16 __attribute__((vector_size(32)));
typedef uint8_t b16 __attribute__((vector_size(16)));
typedef uint8_t b32 __attribute__((vector_size(32)));

// Beyond 2^18 texels the fixed-point coordinate of up to 12 sub-texel bits
// would pass 2^31, the vector form's integers.
constexpr float kLaneCoordinateLimit = 262144.0f;

// Every lane's bits as int32, for the all-ones masks comparisons give.
i8 selectInt(i8 mask, i8 a, i8 b) {
  return (a & mask) | (b & ~mask);
}
i8 clampInt(i8 v, int lo, int hi) {
  const i8 l = simd::splat<i8>(lo), h = simd::splat<i8>(hi);
#if defined(__AVX2__)
  // vpmaxsd/vpminsd: GCC made the selects below two compares and two blends.
  const __m256i low = _mm256_max_epi32(reinterpret_cast<__m256i>(v), reinterpret_cast<__m256i>(l));
  return reinterpret_cast<i8>(_mm256_min_epi32(low, reinterpret_cast<__m256i>(h)));
#else
  v = selectInt(v < l, l, v);
  return selectInt(v > h, h, v);
#endif
}

// wrapIndex lane by lane (texture.cpp): clamp into [0, n), or i mod n.
i8 wrapLanes(i8 i, int n, Wrap w) {
  if (w == Wrap::ClampToEdge) return clampInt(i, 0, n - 1);
  const i8 r = i % simd::splat<i8>(n);
  return selectInt(r < 0, r + n, r);
}

// subtexelCoordinate(u, bits) of every lane, as int32: (u - 1/2) 2^bits in
// double (exact, as there), rounded to nearest even by adding 1.5 x 2^52,
// whose sum is an integer-spaced double whose low word is the rounded
// value's two's complement for |value| < 2^31.
//
// From 2 bits on, in float: u 2^bits is exact (a power-of-two scale below
// 2^30), and 2^(bits-1) is an even integer, so subtracting it after rounding
// moves neither the nearest integer nor a tie's even choice; cvtps2dq rounds
// to nearest even (the default MXCSR, as the double form's sum assumes).
i8 subtexelLanes(f8 u, int bits) {
#if defined(__AVX__)
  if (bits >= 2) {
    const f8 x = u * static_cast<float>(1 << bits);
    const i8 r = reinterpret_cast<i8>(_mm256_cvtps_epi32(reinterpret_cast<__m256>(x)));
    return r - (1 << (bits - 1));
  }
#endif
  const auto scale = static_cast<double>(int64_t{1} << bits);
  constexpr double kRound = 6755399441055744.0;  // 1.5 x 2^52
  const d4 lo = __builtin_convertvector(__builtin_shufflevector(u, u, 0, 1, 2, 3), d4);
  const d4 hi = __builtin_convertvector(__builtin_shufflevector(u, u, 4, 5, 6, 7), d4);
  const d4 rlo = (lo - 0.5) * scale + kRound, rhi = (hi - 0.5) * scale + kRound;
  return __builtin_shufflevector(reinterpret_cast<i8>(rlo), reinterpret_cast<i8>(rhi), 0, 2, 4, 6,
                                 8, 10, 12, 14);
}

// floor(u) of every lane as int32 (|u| below the lane limit).
i8 floorLanes(f8 u) {
  const i8 t = __builtin_convertvector(u, i8);  // toward zero
  const f8 back = __builtin_convertvector(t, f8);
  return selectInt(back > u, t - 1, t);
}

// Texel (x, y) of face 0 for every lane: x, y in the image.
struct Texels {
  f8 c[4];
};

i8 gather32(const uint8_t* base, i8 offsets) {
#if defined(__AVX2__)
  return reinterpret_cast<i8>(_mm256_i32gather_epi32(reinterpret_cast<const int*>(base),
                                                     reinterpret_cast<__m256i>(offsets), 1));
#else
  i8 r;
  for (int k = 0; k < 8; ++k)
    std::memcpy(&r[k], base + offsets[k], 4);
  return r;
#endif
}

// Eight RGBA8 texels, one a lane, decoded by the model's unorm_decode
// (`divide`: UnormDecode::Divide).
Texels decodeRgba8(u8 v, bool divide) {
  Texels t;
  for (int c = 0; c < 4; ++c) {
    // Unsigned, so that the top byte needs no mask after its shift.
    const u8 channel = c == 3 ? v >> 24 : (v >> (8 * c)) & 255u;
    const f8 byte = __builtin_convertvector(reinterpret_cast<i8>(channel), f8);
    t.c[c] = divide ? unorm8DecodeLanes(byte) : byte * simd::splat<f8>(1.0f / 255.0f);
  }
  return t;
}

// A fetch of face 0 at lanes' texels, by format: inlined into the filter.
struct Rgba8Texels {
  const uint8_t* base;
  int pitch;
  bool divide;  // the model's unorm_decode
  Texels operator()(i8 x, i8 y) const {
    return decodeRgba8(reinterpret_cast<u8>(gather32(base, y * pitch + x * 4)), divide);
  }
};
struct R32fTexels {
  const uint8_t* base;
  int pitch;
  Texels operator()(i8 x, i8 y) const {
    return {{reinterpret_cast<f8>(gather32(base, y * pitch + x * 4)), f8{}, f8{},
             simd::splat<f8>(1.0f)}};
  }
};
struct Rgba32fTexels {
  const uint8_t* base;
  int pitch;
  Texels operator()(i8 x, i8 y) const {
    const i8 offsets = y * pitch + x * 16;
    Texels t;
    for (int c = 0; c < 4; ++c)
      t.c[c] = reinterpret_cast<f8>(gather32(base + 4 * c, offsets));
    return t;
  }
};
// Every other format: Texture::fetch, one texel at a time.
struct FetchedTexels {
  const Texture* tex;
  const PrecisionModel* model;
  Texels operator()(i8 x, i8 y) const {
    Texels t;
    for (int k = 0; k < 8; ++k) {
      const glm::vec4 v = tex->fetch(x[k], y[k], 0, *model);
      for (int c = 0; c < 4; ++c)
        t.c[c][k] = v[c];
    }
    return t;
  }
};

TexelLanes perLane(const Texture& tex, const SamplerState& sm, const PrecisionModel& m, f8 s, f8 t,
                   unsigned mask) {
  TexelLanes r{};
  r.per_lane = true;
  for (unsigned live = mask; live != 0; live &= live - 1) {
    const int k = std::countr_zero(live);
    const glm::vec4 v = sample(tex, sm, m, s[k], t[k]);
    r.r[k] = v.r, r.g[k] = v.g, r.b[k] = v.b, r.a[k] = v.a;
  }
  return r;
}

// sample() filters the face's bytes (Unorm8Filter::FixedPoint8) rather than
// their decoded values.
bool filtersBytes(const ColorSurface& face, const SamplerState& sm, const PrecisionModel& m) {
  return sm.filter != Filter::Nearest && m.unorm8_filter == Unorm8Filter::FixedPoint8 &&
         (face.format() == ColorFormat::RGBA8_UNORM || face.format() == ColorFormat::R8_UNORM);
}

// sampleFace's choice of filter (texture.cpp), where it is WeightedSum,
// FixedPoint8 on RGBA8, or nearest.
bool vectorFormApplies(const Texture& tex, const ColorSurface* face, const SamplerState& sm,
                       const PrecisionModel& m) {
  // A surface of another size assigned to the viewed object: the texture's
  // size no longer bounds the surface's rows, so no gather is safe.
  if (face == nullptr || face->width() != tex.width() || face->height() != tex.height())
    return false;
  if (tex.kind() != TextureKind::Tex2D && tex.kind() != TextureKind::Rectangle) return false;
  if (static_cast<int64_t>(face->pitch()) * face->height() > std::numeric_limits<int32_t>::max())
    return false;
  if (sm.filter == Filter::Nearest) return true;
  // R8's four-byte gathers could read past the surface's last texel.
  if (filtersBytes(*face, sm, m)) return face->format() == ColorFormat::RGBA8_UNORM;
  return m.float_filter == FloatFilter::WeightedSum;
}

// The texels a filter reads for every lane and their weights: nearest reads
// (x0, y0) alone; bilinear reads (x0|x1, y0|y1) with w, or, filtering bytes,
// with the 8-bit weights wu, wv, each lane's weight repeated over its
// texel's four channels in the 16-bit layout of filterBytes (lanes 0-3 in
// `lo`, 4-7 in `hi`). They depend on the coordinate, the texture's kind and
// size, the sampler and the model, and on whether bytes are filtered, only,
// so textures of one kind and size filtered alike share them.
struct Taps {
  bool bilinear = false;
  bool bytes = false;
  i8 x0, x1, y0, y1;
  f8 w[4];
  w16 wu_lo, wu_hi, wv_lo, wv_hi;
};

// A lane's weight (0-255) over its texel's four 16-bit channels.
void spreadWeights(i8 w, w16& lo, w16& hi) {
  const w16 h = reinterpret_cast<w16>(w);  // lane k's weight in 16-bit lane 2k
  lo = __builtin_shufflevector(h, h, 0, 0, 0, 0, 2, 2, 2, 2, 4, 4, 4, 4, 6, 6, 6, 6);
  hi = __builtin_shufflevector(h, h, 8, 8, 8, 8, 10, 10, 10, 10, 12, 12, 12, 12, 14, 14, 14, 14);
}

void setBilinearTaps(int width, int height, const SamplerState& sm, int bits, bool bytes, f8 u,
                     f8 v, Taps& taps) {
  const i8 cu = subtexelLanes(u, bits), cv = subtexelLanes(v, bits);
  const i8 frac = simd::splat<i8>((1 << bits) - 1);
  taps.bilinear = true;
  taps.bytes = bytes;
  if (bytes) {
    spreadWeights(cu & frac, taps.wu_lo, taps.wu_hi);
    spreadWeights(cv & frac, taps.wv_lo, taps.wv_hi);
  } else {
    const f8 scale = simd::splat<f8>(1.0f / static_cast<float>(int64_t{1} << bits));
    const f8 a = __builtin_convertvector(cu & frac, f8) * scale;
    const f8 b = __builtin_convertvector(cv & frac, f8) * scale;
    const f8 one = simd::splat<f8>(1.0f);
    taps.w[0] = (one - a) * (one - b), taps.w[1] = a * (one - b);
    taps.w[2] = (one - a) * b, taps.w[3] = a * b;
  }
  const i8 i0 = cu >> bits, j0 = cv >> bits;
  taps.x0 = wrapLanes(i0, width, sm.wrap_s), taps.x1 = wrapLanes(i0 + 1, width, sm.wrap_s);
  taps.y0 = wrapLanes(j0, height, sm.wrap_t), taps.y1 = wrapLanes(j0 + 1, height, sm.wrap_t);
}

// In place, as sampleOne's result (below). FixedPoint8 takes 8 sub-texel
// bits whatever the model's subtexel_bits.
void setTaps(int width, int height, const SamplerState& sm, const PrecisionModel& m, bool bytes,
             f8 u, f8 v, Taps& taps) {
  if (sm.filter != Filter::Nearest) {
    setBilinearTaps(width, height, sm, bytes ? 8 : m.subtexel_bits, bytes, u, v, taps);
    return;
  }
  taps.bilinear = false;
  taps.bytes = false;
  taps.x0 = wrapLanes(floorLanes(u), width, sm.wrap_s);
  taps.y0 = wrapLanes(floorLanes(v), height, sm.wrap_t);
}

// Tap by tap, each decoded tap folded into the sums at once, so that one
// tap's channels are live, not four taps' sixteen vectors (which spilled
// out of the sixteen ymm registers); the sums keep WeightedSum's order,
// ((t00 w0 + t10 w1) + t01 w2) + t11 w3.
template <class Fetch>
TexelLanes filterLanes(const Fetch& fetch, const Taps& taps) {
  Texels t = fetch(taps.x0, taps.y0);
  if (!taps.bilinear) return {t.c[0], t.c[1], t.c[2], t.c[3]};
  f8 sum[4];
  for (int c = 0; c < 4; ++c)
    sum[c] = t.c[c] * taps.w[0];
  const i8* const xs[3] = {&taps.x1, &taps.x0, &taps.x1};
  const i8* const ys[3] = {&taps.y0, &taps.y1, &taps.y1};
  for (int k = 0; k < 3; ++k) {
    t = fetch(*xs[k], *ys[k]);
    for (int c = 0; c < 4; ++c)
      sum[c] = sum[c] + t.c[c] * taps.w[k + 1];
  }
  return {sum[0], sum[1], sum[2], sum[3]};
}

// Four texels' four channels, one a 16-bit lane, from eight RGBA8 texels.
struct ByteHalves {
  w16 lo, hi;  // texels 0-3, 4-7
};
ByteHalves widen(i8 texels) {
  const b32 v = reinterpret_cast<b32>(texels);
  const b16 lo =
      __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const b16 hi =
      __builtin_shufflevector(v, v, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31);
  return {__builtin_convertvector(lo, w16), __builtin_convertvector(hi, w16)};
}

// lerp8(w, p, q) = p + ((w (q - p) + 128) >> 8), the shift flooring
// (texture.cpp), in 16-bit lanes that wrap: w (q - p) reaches +-65025, but
// the result lies between p and q, so only bits 8-15 of w (q - p) + 128 count,
// and those are the same modulo 2^16: (X mod 2^16) >> 8 is floor(X / 256) mod
// 256, and adding p modulo 2^16 leaves the result in the low byte.
w16 lerpBytes(w16 w, w16 p, w16 q) {
  return (p + ((w * (q - p) + 128) >> 8)) & 255;
}
ByteHalves lerpBytes(w16 w_lo, w16 w_hi, ByteHalves p, ByteHalves q) {
  return {lerpBytes(w_lo, p.lo, q.lo), lerpBytes(w_hi, p.hi, q.hi)};
}

// Unorm8Filter::FixedPoint8 on RGBA8 (bilinearFixed8 in texture.cpp): the
// bytes lerped along x, then y, then decoded.
TexelLanes filterBytes(const ColorSurface& face, bool divide, const Taps& taps) {
  const uint8_t* base = face.row(0);
  const int pitch = face.pitch();
  const auto fetch = [&](i8 x, i8 y) { return widen(gather32(base, y * pitch + x * 4)); };
  const ByteHalves top =
      lerpBytes(taps.wu_lo, taps.wu_hi, fetch(taps.x0, taps.y0), fetch(taps.x1, taps.y0));
  const ByteHalves bottom =
      lerpBytes(taps.wu_lo, taps.wu_hi, fetch(taps.x0, taps.y1), fetch(taps.x1, taps.y1));
  const ByteHalves r = lerpBytes(taps.wv_lo, taps.wv_hi, top, bottom);
  const b16 lo = __builtin_convertvector(r.lo, b16), hi = __builtin_convertvector(r.hi, b16);
  const b32 packed =
      __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17,
                              18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31);
  const Texels t = decodeRgba8(reinterpret_cast<u8>(packed), divide);
  return {t.c[0], t.c[1], t.c[2], t.c[3]};
}

// The filter with the face's format's fetch.
TexelLanes filterFace(const Texture& tex, const ColorSurface& face, const PrecisionModel& m,
                      const Taps& taps) {
  if (taps.bytes) return filterBytes(face, m.unorm_decode == UnormDecode::Divide, taps);
  const uint8_t* base = face.row(0);
  switch (face.format()) {
    case ColorFormat::RGBA8_UNORM:
      return filterLanes(Rgba8Texels{base, face.pitch(), m.unorm_decode == UnormDecode::Divide},
                         taps);
    case ColorFormat::R32F:
      return filterLanes(R32fTexels{base, face.pitch()}, taps);
    case ColorFormat::RGBA32F:
      return filterLanes(Rgba32fTexels{base, face.pitch()}, taps);
    default:
      return filterLanes(FetchedTexels{&tex, &m}, taps);
  }
}

// The live lanes' coordinates in texels, or false where a lane is beyond the
// vector form's limit (NaN fails both comparisons, so it is too).
bool texelCoordinates(const Texture& tex, f8 s, f8 t, i8 live, f8& u, f8& v) {
  const f8 zero{};
  u = simd::select(live, s, zero), v = simd::select(live, t, zero);
  if (tex.kind() != TextureKind::Rectangle) {
    u = u * static_cast<float>(tex.width());
    v = v * static_cast<float>(tex.height());
  }
  const f8 limit = simd::splat<f8>(kLaneCoordinateLimit);
  return simd::bitsOf((u < limit) & (u > -limit) & (v < limit) & (v > -limit)) == 0xffu;
}

// What one texture's taps are good for: another texture of its kind and
// size, filtered alike (bytes or values).
struct SharedTaps {
  const Texture* owner = nullptr;
  Taps taps;
  bool fits(const Texture& tex, bool bytes) const {
    return owner != nullptr && owner->kind() == tex.kind() && owner->width() == tex.width() &&
           owner->height() == tex.height() && taps.bytes == bytes;
  }
};

// Written into `out` in place: a TexelLanes returned and then assigned was
// copied in sixteen-byte halves, which the caller's thirty-two-byte loads
// could not forward from.
void sampleOne(const Texture& tex, const SamplerState& sm, const PrecisionModel& m, f8 s, f8 t,
               unsigned mask, SharedTaps& shared, TexelLanes& out) {
  const ColorSurface* face = tex.colorFace(0);
  if (!vectorFormApplies(tex, face, sm, m)) {
    out = perLane(tex, sm, m, s, t, mask);
    return;
  }
  // Lanes outside the mask sample texel (0, 0) and are zeroed below.
  const i8 live = simd::laneMask8(mask);
  const bool bytes = filtersBytes(*face, sm, m);
  const bool reused = shared.fits(tex, bytes);
  if (!reused) {
    f8 u, v;
    if (!texelCoordinates(tex, s, t, live, u, v)) {
      out = perLane(tex, sm, m, s, t, mask);
      return;
    }
    shared.owner = &tex;
    setTaps(tex.width(), tex.height(), sm, m, bytes, u, v, shared.taps);
  }
  const TexelLanes r = filterFace(tex, *face, m, shared.taps);
  const f8 zero{};
  out.r = simd::select(live, r.r, zero), out.g = simd::select(live, r.g, zero);
  out.b = simd::select(live, r.b, zero), out.a = simd::select(live, r.a, zero);
  out.per_lane = false;
  out.shared_taps = reused;
}

}  // namespace

TexelLanes sampleLanes(const Texture& tex, const SamplerState& sampler, const PrecisionModel& model,
                       f8 s, f8 t, unsigned mask) {
  SharedTaps none;
  TexelLanes r;
  sampleOne(tex, sampler, model, s, t, mask, none, r);
  return r;
}

void sampleLanes(std::span<const Texture* const> textures, const SamplerState& sampler,
                 const PrecisionModel& model, f8 s, f8 t, unsigned mask,
                 std::span<TexelLanes> out) {
  assert(out.size() == textures.size());
  SharedTaps shared;
  for (size_t i = 0; i < textures.size(); ++i)
    sampleOne(*textures[i], sampler, model, s, t, mask, shared, out[i]);
}

}  // namespace raster
