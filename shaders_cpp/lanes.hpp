// Arithmetic written once for both forms of a fragment program: F = float
// (one sample, raster::FragmentInput) or simd::f8 (a block row's eight lanes,
// raster::FragmentLanes). Every operation is the IEEE operation glm performs,
// in glm's order (dot: (x x' + y y') + z z'; normalize: v * (1 / sqrt(dot));
// max(x, y): x < y ? y : x), so a program written on these gives the bits
// its glm form gave, in either form. Branches become masks: `lit` lanes take
// the new value, the others keep theirs; `any` lets a body skip work no lane
// needs, which is the one-sample form's early `continue`.
#pragma once

#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <type_traits>
#include <utility>

#include "raster/fragment.hpp"
#include "raster/fragment_lanes.hpp"
#include "raster/sample_lanes.hpp"
#include "raster/simd.hpp"
#include "raster/texture.hpp"

namespace shaders::lanes {

using raster::simd::f8;

template <class F>
using Mask = decltype(F{} < F{});  // bool, or simd::i8

// s in every lane.
template <class F>
F broadcast(float s) {
  if constexpr (std::is_same_v<F, float>) {
    return s;
  } else {
    return raster::simd::splat<F>(s);
  }
}
inline float select(bool m, float a, float b) {
  return m ? a : b;
}
inline f8 select(raster::simd::i8 m, f8 a, f8 b) {
  return raster::simd::select(m, a, b);
}
inline bool any(bool m) {
  return m;
}
inline bool any(raster::simd::i8 m) {
  return raster::simd::bitsOf(m) != 0;
}
inline bool andNot(bool a, bool b) {
  return a && !b;
}
inline raster::simd::i8 andNot(raster::simd::i8 a, raster::simd::i8 b) {
  return a & ~b;
}
inline float sqrt(float x) {
  return std::sqrt(x);
}
inline f8 sqrt(f8 x) {
  return raster::simd::sqrt(x);
}
// std::clamp's comparisons in its order: x < lo ? lo : (hi < x ? hi : x), so
// NaN passes through.
inline float clamp(float x, float lo, float hi) {
  return x < lo ? lo : (hi < x ? hi : x);
}
inline f8 clamp(f8 x, float lo, float hi) {
  const f8 l = raster::simd::splat<f8>(lo), h = raster::simd::splat<f8>(hi);
  return select(x < l, l, select(h < x, h, x));
}
// !std::isfinite: the exponent is all ones (infinities and NaN).
inline bool notFinite(float x) {
  return !std::isfinite(x);
}
inline raster::simd::i8 notFinite(f8 x) {
  const auto e = raster::simd::splat<raster::simd::i8>(0x7f800000);
  return (std::bit_cast<raster::simd::i8>(x) & e) == e;
}
inline float nearbyint(float x) {
  return std::nearbyint(x);
}
inline f8 nearbyint(f8 x) {
  return raster::simd::nearbyint(x);
}
template <class F>
F max(F x, F y) {
  return select(x < y, y, x);
}

template <class F>
struct Vec3 {
  F x, y, z;
};
template <class F>
Vec3<F> broadcast(const glm::vec3& v) {
  return {broadcast<F>(v.x), broadcast<F>(v.y), broadcast<F>(v.z)};
}
template <class F>
Vec3<F> operator+(const Vec3<F>& a, const Vec3<F>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class F>
Vec3<F> operator-(const Vec3<F>& a, const Vec3<F>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class F>
Vec3<F> operator-(const Vec3<F>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class F>
Vec3<F> operator*(const Vec3<F>& a, const Vec3<F>& b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
template <class F>
Vec3<F> operator*(const Vec3<F>& a, F s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class F>
Vec3<F> operator*(F s, const Vec3<F>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class F>
F dot(const Vec3<F>& a, const Vec3<F>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class F>
Vec3<F> normalize(const Vec3<F>& v) {
  return v * (broadcast<F>(1.0f) / sqrt(dot(v, v)));
}
template <class F>
Vec3<F> select(Mask<F> m, const Vec3<F>& a, const Vec3<F>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

template <class F>
struct Vec4 {
  F x, y, z, w;
};

// The lane type of a program input: float or simd::f8.
template <class In>
using LaneOf = std::remove_cvref_t<decltype(std::declval<In>().varyings[0])>;

// The four channels of texel(k) for every lane k of the mask; lanes outside
// it read nothing and are 0.
template <class Texel>
Vec4<f8> gatherLanes(unsigned mask, const Texel& texel) {
  Vec4<f8> r{f8{}, f8{}, f8{}, f8{}};  // not r{}: GCC zeroes that with `rep stos`
  for (unsigned m = mask; m != 0; m &= m - 1) {
    const int k = std::countr_zero(m);
    const glm::vec4 t = texel(k);
    r.x[k] = t.x, r.y[k] = t.y, r.z[k] = t.z, r.w[k] = t.w;
  }
  return r;
}

// Texel fetch at the sample's pixel (Texture::fetch), lane by lane.
template <int N>
Vec4<float> fetchAtPixel(const raster::Texture& tex, const raster::FragmentInput<N>& in) {
  const glm::vec4 t = tex.fetch(in.x, in.y);
  return {t.x, t.y, t.z, t.w};
}
// A full row of Texture::fetchRow8's formats is one load.
template <int N>
Vec4<f8> fetchAtPixel(const raster::Texture& tex, const raster::FragmentLanes<N>& in) {
  std::array<f8, 4> t;
  if (in.mask == 0xffu && tex.fetchRow8(in.x, in.y, t)) return {t[0], t[1], t[2], t[3]};
  return gatherLanes(in.mask, [&](int k) { return tex.fetch(in.x + k, in.y); });
}
// The red channel alone (a V texture's fetch): a full row of the formats of
// Texture::fetchRedRow8 is one load, other rows fetch lane by lane (0
// outside the mask).
template <int N>
float fetchRedAtPixel(const raster::Texture& tex, const raster::FragmentInput<N>& in) {
  return tex.fetch(in.x, in.y).r;
}
template <int N>
f8 fetchRedAtPixel(const raster::Texture& tex, const raster::FragmentLanes<N>& in) {
  f8 red{};
  if (in.mask == 0xffu && tex.fetchRedRow8(in.x, in.y, red)) return red;
  for (unsigned m = in.mask; m != 0; m &= m - 1) {
    const int k = std::countr_zero(m);
    red[k] = tex.fetch(in.x + k, in.y).r;
  }
  return red;
}
// raster::sample at (s, t): the row form through raster::sampleLanes.
template <int N>
Vec4<float> sampleAt(const raster::Texture& tex, const raster::SamplerState& sampler,
                     const raster::FragmentInput<N>& in, float s, float t) {
  const glm::vec4 c = raster::sample(tex, sampler, *in.model, s, t);
  return {c.x, c.y, c.z, c.w};
}
template <int N>
Vec4<f8> sampleAt(const raster::Texture& tex, const raster::SamplerState& sampler,
                  const raster::FragmentLanes<N>& in, f8 s, f8 t) {
  const raster::TexelLanes c = raster::sampleLanes(tex, sampler, *in.model, s, t, in.mask);
  return {c.r, c.g, c.b, c.a};
}

// Adds the shaded samples where m holds to a counter of the frame's: one
// sample adds 1 or 0; a row adds its lanes in one fetch_add, or none.
template <int N>
void countWhere(std::atomic<uint64_t>& counter, const raster::FragmentInput<N>& /*in*/, bool m) {
  if (m) counter.fetch_add(1, std::memory_order_relaxed);
}
template <int N>
void countWhere(std::atomic<uint64_t>& counter, const raster::FragmentLanes<N>& in,
                raster::simd::i8 m) {
  const int n = std::popcount(raster::simd::bitsOf(m) & in.mask);
  if (n != 0) counter.fetch_add(static_cast<uint64_t>(n), std::memory_order_relaxed);
}

// Colour output t of either form.
template <int T>
void writeColor(raster::FragmentOutput<T>& out, int t, const Vec4<float>& c) {
  out.color[t] = glm::vec4(c.x, c.y, c.z, c.w);
}
template <int T>
void writeColor(raster::FragmentLanesOutput<T>& out, int t, const Vec4<f8>& c) {
  out.color[t] = {c.x, c.y, c.z, c.w};
}

}  // namespace shaders::lanes
