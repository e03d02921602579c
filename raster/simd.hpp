// Four-lane vectors through the GCC/Clang vector extensions, for the block
// loops of the rasterizer. Each lane does exactly the IEEE operation the
// scalar rule does (no FMA: -ffp-contract=off applies), so vector and scalar
// paths give the same bits; SSE2 is enough, wider ISAs only go faster.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

namespace raster::simd {

typedef double d4 __attribute__((vector_size(32)));
typedef float f4 __attribute__((vector_size(16)));
typedef int32_t i4 __attribute__((vector_size(16)));
typedef uint32_t u4 __attribute__((vector_size(16)));
typedef uint8_t b4 __attribute__((vector_size(4)));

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

template <class V>
inline V splat(Lane<V> s) {
  return V{} + s;
}

// Lane-wise select by an all-ones / all-zeros mask.
inline f4 select(i4 mask, f4 a, f4 b) {
  return reinterpret_cast<f4>((reinterpret_cast<i4>(a) & mask) | (reinterpret_cast<i4>(b) & ~mask));
}
inline u4 select(i4 mask, u4 a, u4 b) {
  return (a & reinterpret_cast<u4>(mask)) | (b & ~reinterpret_cast<u4>(mask));
}
// (a > b ? a : b) and (a < b ? a : b) lane by lane: the x86 maxss/minss rules.
inline f4 maxOf(f4 a, f4 b) {
  return select(a > b, a, b);
}
inline f4 minOf(f4 a, f4 b) {
  return select(a < b, a, b);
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
  return select(a < b, a, b);
}
inline u4 maxOf(u4 a, u4 b) {
  return select(a > b, a, b);
}

}  // namespace raster::simd
