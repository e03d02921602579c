// FNV-1a, 64 bit: the hash of golden buffers, of the reference's cache key
// and of every pinned value in the tests. One definition, so that a pinned
// hash in a test and one in data/golden mean the same function.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pipeline {

inline constexpr uint64_t kFnv1aOffset = 1469598103934665603ull;
inline constexpr uint64_t kFnv1aPrime = 1099511628211ull;

inline uint64_t fnv1a(const void* data, size_t n, uint64_t h = kFnv1aOffset) {
  const auto* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < n; ++i)
    h = (h ^ p[i]) * kFnv1aPrime;
  return h;
}

// Incremental form: add() bytes, value() a trivially copyable object's bytes.
struct Fnv1a {
  uint64_t h = kFnv1aOffset;
  void add(const void* data, size_t n) { h = fnv1a(data, n, h); }
  template <class T>
  void value(const T& v) {
    add(&v, sizeof v);
  }
};

}  // namespace pipeline
