// Storage for the planes of surfaces: large ones on transparent huge pages.
// A frame touches each surface for the first time in its first pass, and on
// 4 KiB pages that is one page fault per 4 KiB; on a virtual machine those
// faults cost more than the pass (ssoc07's first 512x512 frame took 159 ms
// against 40 ms warm, bench/README.md "Cold start"). A plane of at least
// kHugePlaneBytes is mapped at a 2 MiB boundary, rounded up to whole 2 MiB
// pages and advised MADV_HUGEPAGE, so the kernel (THP in "madvise" mode,
// Debian's default) maps it 2 MiB at a time; a freed one is kept (up to
// kPooledPlaneBytes in all) for the next plane of the same capacity, so a
// later frame faults nothing. Speed only, never a byte: the plane is
// value-initialised as any std::vector is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace raster {

inline constexpr size_t kHugePageBytes = size_t{2} << 20;
inline constexpr size_t kHugePlaneBytes = size_t{1} << 20;
inline constexpr size_t kPooledPlaneBytes = size_t{512} << 20;

// Bytes of memory a plane of `bytes` bytes takes (whole huge pages past the
// threshold).
constexpr size_t planeCapacityBytes(size_t bytes) {
  return bytes < kHugePlaneBytes ? bytes
                                 : (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
}

void* allocatePlane(size_t bytes);
void freePlane(void* p, size_t bytes) noexcept;
// Large planes since the process began: newly mapped, and taken from the
// pool; and the bytes the pool holds now.
struct PlaneStats {
  uint64_t mapped = 0, reused = 0;
  size_t pooled_bytes = 0;
};
PlaneStats planeStats();
// Unmaps every pooled plane (a program done with frames, or a test that
// needs an empty pool); the planes in use are not touched.
void releasePooledPlanes();

template <class T>
struct PlaneAllocator {
  using value_type = T;
  PlaneAllocator() = default;
  template <class U>
  PlaneAllocator(const PlaneAllocator<U>&) noexcept {}  // NOLINT(google-explicit-constructor)
  T* allocate(size_t n) {
    if (n > SIZE_MAX / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(allocatePlane(n * sizeof(T)));
  }
  void deallocate(T* p, size_t n) noexcept { freePlane(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const PlaneAllocator<U>&) const noexcept {
    return true;
  }
};

template <class T>
using Plane = std::vector<T, PlaneAllocator<T>>;

}  // namespace raster
