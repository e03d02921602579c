// Four- and eight-lane vectors through the GCC/Clang vector extensions, for
// the block loops of the rasterizer and the fragment programs' row form
// (fragment_lanes.hpp). Each lane does exactly the IEEE operation the scalar
// rule does (no FMA: -ffp-contract=off applies), so vector and scalar paths
// give the same bits; SSE2 is enough, wider ISAs only go faster.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>
#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace raster::simd {

typedef double d4 __attribute__((vector_size(32)));
typedef float f4 __attribute__((vector_size(16)));
typedef int32_t i4 __attribute__((vector_size(16)));
typedef uint32_t u4 __attribute__((vector_size(16)));
typedef uint8_t b4 __attribute__((vector_size(4)));
typedef uint8_t b8 __attribute__((vector_size(8)));
typedef float f8 __attribute__((vector_size(32)));
typedef int32_t i8 __attribute__((vector_size(32)));   // f8 comparisons: all ones or zeros
typedef uint32_t u8 __attribute__((vector_size(32)));  // eight unsigned lanes (depth keys)
typedef int64_t l4 __attribute__((vector_size(32)));   // edge values

template <class V, class T>
inline V load(const T* p) {
  V v;
  std::memcpy(&v, p, sizeof(V));
  return v;
}
template <class V, class T>
inline void store(T* p, V v) {
  std::memcpy(p, &v, sizeof(V));
}
template <class V>
using Lane = std::remove_cvref_t<decltype(std::declval<V>()[0])>;

// Every lane s. s - 0 is s for every s, -0 included (V{} + s would turn -0
// into +0), and compiles to one broadcast.
template <class V>
inline V splat(Lane<V> s) {
  return s - V{};
}

// Bit i set when lane i is negative (a comparison's all-ones lanes are):
// a movemask where AVX has one for the type, else lane by lane.
template <class V>
inline unsigned signBits(V v) {
#if defined(__AVX__)
  if constexpr (std::is_same_v<V, l4>)
    return static_cast<unsigned>(_mm256_movemask_pd(reinterpret_cast<__m256d>(v)));
  if constexpr (std::is_same_v<V, i8>)
    return static_cast<unsigned>(_mm256_movemask_ps(reinterpret_cast<__m256>(v)));
#endif
  unsigned m = 0;
  for (int i = 0; i < static_cast<int>(sizeof(V) / sizeof(v[0])); ++i)
    m |= static_cast<unsigned>(v[i] < 0) << i;
  return m;
}

// Lane-wise select by an all-ones / all-zeros mask.
inline f4 select(i4 mask, f4 a, f4 b) {
  return reinterpret_cast<f4>((reinterpret_cast<i4>(a) & mask) | (reinterpret_cast<i4>(b) & ~mask));
}
inline u4 select(i4 mask, u4 a, u4 b) {
  return (a & reinterpret_cast<u4>(mask)) | (b & ~reinterpret_cast<u4>(mask));
}
// (a > b ? a : b) and (a < b ? a : b) lane by lane: the x86 maxps/minps rules
// (b for a NaN and for equal zeros), so the instructions where there are some.
inline f4 maxOf(f4 a, f4 b) {
#if defined(__AVX__)
  return reinterpret_cast<f4>(_mm_max_ps(reinterpret_cast<__m128>(a), reinterpret_cast<__m128>(b)));
#else
  return select(a > b, a, b);
#endif
}
inline f4 minOf(f4 a, f4 b) {
#if defined(__AVX__)
  return reinterpret_cast<f4>(_mm_min_ps(reinterpret_cast<__m128>(a), reinterpret_cast<__m128>(b)));
#else
  return select(a < b, a, b);
#endif
}

// The mask of lanes whose bit is set in the low four bits of m.
inline i4 laneMask(unsigned m) {
  const u4 bits = {1u, 2u, 4u, 8u};
  return reinterpret_cast<i4>((splat<u4>(m) & bits) != 0u);
}

// Bit i set when lane i of the mask is set (a movemask).
inline unsigned bitsOf(i4 mask) {
  const u4 b = reinterpret_cast<u4>(mask) & u4{1u, 2u, 4u, 8u};
  return b[0] | b[1] | b[2] | b[3];
}

inline u4 minOf(u4 a, u4 b) {
#if defined(__AVX__)
  return reinterpret_cast<u4>(
      _mm_min_epu32(reinterpret_cast<__m128i>(a), reinterpret_cast<__m128i>(b)));
#else
  return select(a < b, a, b);
#endif
}
inline u4 maxOf(u4 a, u4 b) {
#if defined(__AVX__)
  return reinterpret_cast<u4>(
      _mm_max_epu32(reinterpret_cast<__m128i>(a), reinterpret_cast<__m128i>(b)));
#else
  return select(a > b, a, b);
#endif
}

inline f8 select(i8 mask, f8 a, f8 b) {
  return reinterpret_cast<f8>((reinterpret_cast<i8>(a) & mask) | (reinterpret_cast<i8>(b) & ~mask));
}
inline u8 select(i8 mask, u8 a, u8 b) {
  return (a & reinterpret_cast<u8>(mask)) | (b & ~reinterpret_cast<u8>(mask));
}
// As the four-lane maxOf and minOf.
inline f8 maxOf(f8 a, f8 b) {
#if defined(__AVX__)
  return reinterpret_cast<f8>(
      _mm256_max_ps(reinterpret_cast<__m256>(a), reinterpret_cast<__m256>(b)));
#else
  return select(a > b, a, b);
#endif
}
inline f8 minOf(f8 a, f8 b) {
#if defined(__AVX__)
  return reinterpret_cast<f8>(
      _mm256_min_ps(reinterpret_cast<__m256>(a), reinterpret_cast<__m256>(b)));
#else
  return select(a < b, a, b);
#endif
}
inline u8 minOf(u8 a, u8 b) {
#if defined(__AVX2__)
  return reinterpret_cast<u8>(
      _mm256_min_epu32(reinterpret_cast<__m256i>(a), reinterpret_cast<__m256i>(b)));
#else
  return select(reinterpret_cast<i8>(a < b), a, b);
#endif
}
inline u8 maxOf(u8 a, u8 b) {
#if defined(__AVX2__)
  return reinterpret_cast<u8>(
      _mm256_max_epu32(reinterpret_cast<__m256i>(a), reinterpret_cast<__m256i>(b)));
#else
  return select(reinterpret_cast<i8>(a > b), a, b);
#endif
}
// The lanes' low and high halves as one vector of eight.
inline f8 join(f4 lo, f4 hi) {
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
}
// The mask of lanes whose bit is set in the low eight bits of m.
inline i8 laneMask8(unsigned m) {
  const i8 bits = {1, 2, 4, 8, 16, 32, 64, 128};
  return (splat<i8>(static_cast<int32_t>(m)) & bits) != 0;
}
// Bit i set when lane i of the mask is set.
inline unsigned bitsOf(i8 mask) {
  return signBits(mask);
}
// The correctly rounded square root of every lane (IEEE, as sqrtss).
inline f8 sqrt(f8 v) {
#if defined(__AVX__)
  return reinterpret_cast<f8>(_mm256_sqrt_ps(reinterpret_cast<__m256>(v)));
#else
  f8 r;
  for (int i = 0; i < 8; ++i)
    r[i] = std::sqrt(v[i]);
  return r;
#endif
}

// The least integer not below each lane (IEEE roundToIntegralTowardPositive,
// exact), as std::ceil.
inline f8 ceil(f8 v) {
#if defined(__AVX__)
  return reinterpret_cast<f8>(
      _mm256_round_ps(reinterpret_cast<__m256>(v), _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC));
#else
  f8 r;
  for (int i = 0; i < 8; ++i)
    r[i] = std::ceil(v[i]);
  return r;
#endif
}

// Each lane rounded to an integer in the current rounding mode, as
// std::nearbyint (exact).
inline f8 nearbyint(f8 v) {
#if defined(__AVX__)
  return reinterpret_cast<f8>(
      _mm256_round_ps(reinterpret_cast<__m256>(v), _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC));
#else
  f8 r;
  for (int i = 0; i < 8; ++i)
    r[i] = std::nearbyint(v[i]);
  return r;
#endif
}

// fl(a b + c) in every lane, one rounding: vfmadd where the ISA has it, else
// std::fma (the same bits). Explicit, never a contraction of a b + c.
inline f8 fma(f8 a, f8 b, f8 c) {
#if defined(__FMA__)
  return reinterpret_cast<f8>(_mm256_fmadd_ps(
      reinterpret_cast<__m256>(a), reinterpret_cast<__m256>(b), reinterpret_cast<__m256>(c)));
#else
  f8 r;
  for (int i = 0; i < 8; ++i)
    r[i] = std::fma(a[i], b[i], c[i]);
  return r;
#endif
}

#if defined(__AVX2__)
// The 32 lanes of q, each an integer in [0, 255], as bytes in lane order.
inline __m256i packBytes(const i8 (&q)[4]) {
  const __m256i ab =
      _mm256_packus_epi32(reinterpret_cast<__m256i>(q[0]), reinterpret_cast<__m256i>(q[1]));
  const __m256i cd =
      _mm256_packus_epi32(reinterpret_cast<__m256i>(q[2]), reinterpret_cast<__m256i>(q[3]));
  // The packs interleave per 128-bit half: dwords a0 b0 c0 d0 a1 b1 c1 d1.
  return _mm256_permutevar8x32_epi32(_mm256_packus_epi16(ab, cd),
                                     _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7));
}
#endif

// p[i] = min(p[i] + q[i / 8][i % 8], 255) for the 32 bytes at p, where every
// lane of q holds an integer in [0, 255]: packed to bytes and added with
// unsigned saturation (vpaddusb) where AVX2 is there.
inline void addBytesSaturated(const i8 (&q)[4], uint8_t* p) {
#if defined(__AVX2__)
  const __m256i dst = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), _mm256_adds_epu8(packBytes(q), dst));
#else
  for (int k = 0; k < 32; ++k)
    p[k] = static_cast<uint8_t>(std::min(q[k / 8][k % 8] + int32_t{p[k]}, 255));
#endif
}

// p[i] = q[i / 8][i % 8] for the 32 bytes at p, each lane an integer in [0, 255].
inline void storeBytes(const i8 (&q)[4], uint8_t* p) {
#if defined(__AVX2__)
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), packBytes(q));
#else
  for (int k = 0; k < 32; ++k)
    p[k] = static_cast<uint8_t>(q[k / 8][k % 8]);
#endif
}

// Four channel vectors of eight pixels to the pixels' RGBA, pixel after
// pixel (32 floats, 128 bytes at out): a 4 x 8 transpose by shuffles.
inline void storeInterleaved(const f8 (&channel)[4], void* out) {
  auto* bytes = static_cast<unsigned char*>(out);
  const f8 rg_lo = __builtin_shufflevector(channel[0], channel[1], 0, 8, 1, 9, 4, 12, 5, 13);
  const f8 rg_hi = __builtin_shufflevector(channel[0], channel[1], 2, 10, 3, 11, 6, 14, 7, 15);
  const f8 ba_lo = __builtin_shufflevector(channel[2], channel[3], 0, 8, 1, 9, 4, 12, 5, 13);
  const f8 ba_hi = __builtin_shufflevector(channel[2], channel[3], 2, 10, 3, 11, 6, 14, 7, 15);
  // px04: pixels 0 and 4, and so on.
  const f8 px04 = __builtin_shufflevector(rg_lo, ba_lo, 0, 1, 8, 9, 4, 5, 12, 13);
  const f8 px15 = __builtin_shufflevector(rg_lo, ba_lo, 2, 3, 10, 11, 6, 7, 14, 15);
  const f8 px26 = __builtin_shufflevector(rg_hi, ba_hi, 0, 1, 8, 9, 4, 5, 12, 13);
  const f8 px37 = __builtin_shufflevector(rg_hi, ba_hi, 2, 3, 10, 11, 6, 7, 14, 15);
  store(bytes, __builtin_shufflevector(px04, px15, 0, 1, 2, 3, 8, 9, 10, 11));
  store(bytes + 32, __builtin_shufflevector(px26, px37, 0, 1, 2, 3, 8, 9, 10, 11));
  store(bytes + 64, __builtin_shufflevector(px04, px15, 4, 5, 6, 7, 12, 13, 14, 15));
  store(bytes + 96, __builtin_shufflevector(px26, px37, 4, 5, 6, 7, 12, 13, 14, 15));
}

}  // namespace raster::simd
