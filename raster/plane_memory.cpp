#include "raster/plane_memory.hpp"

#include <sanitizer/asan_interface.h>  // no-ops without AddressSanitizer
#include <sys/mman.h>

#include <cstdint>
#include <map>
#include <mutex>

namespace raster {

namespace {

// Freed large planes by capacity, for the next surface of the same size: a
// later frame of the same technique reuses its planes without a fault.
struct PlanePool {
  std::mutex mutex;
  std::multimap<size_t, void*> free_planes;
  size_t pooled_bytes = 0;
  uint64_t mapped = 0, reused = 0;
};

PlanePool& pool() {
  static PlanePool* p = new PlanePool;  // never destroyed: planes may outlive statics
  return *p;
}

// capacity bytes at a 2 MiB boundary, advised huge: map one page more and
// unmap the unaligned head and tail.
void* mapHugeAligned(size_t capacity) {
  const size_t span = capacity + kHugePageBytes;
  void* raw = mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  char* const base = static_cast<char*>(raw);
  const size_t head =
      (kHugePageBytes - reinterpret_cast<uintptr_t>(raw) % kHugePageBytes) % kHugePageBytes;
  if (head > 0) munmap(base, head);
  const size_t tail = span - head - capacity;
  if (tail > 0) munmap(base + head + capacity, tail);
  void* p = base + head;
  // Advice only: where THP is off the plane is simply on small pages.
  (void)madvise(p, capacity, MADV_HUGEPAGE);
  return p;
}

// Under AddressSanitizer the rounding up to whole pages stays out of bounds:
// a read or write past the plane's bytes is reported as on the heap.
void exposeOnly(void* plane, size_t bytes, size_t capacity) {
  ASAN_UNPOISON_MEMORY_REGION(plane, bytes);
  ASAN_POISON_MEMORY_REGION(static_cast<char*>(plane) + bytes, capacity - bytes);
}

}  // namespace

void* allocatePlane(size_t bytes) {
  if (bytes < kHugePlaneBytes) return ::operator new(bytes);
  const size_t capacity = planeCapacityBytes(bytes);
  PlanePool& p = pool();
  {
    const std::lock_guard<std::mutex> lock(p.mutex);
    const auto it = p.free_planes.find(capacity);
    if (it != p.free_planes.end()) {
      void* plane = it->second;
      p.free_planes.erase(it);
      p.pooled_bytes -= capacity;
      ++p.reused;
      exposeOnly(plane, bytes, capacity);
      return plane;
    }
    ++p.mapped;
  }
  void* plane = mapHugeAligned(capacity);
  exposeOnly(plane, bytes, capacity);
  return plane;
}

void freePlane(void* plane, size_t bytes) noexcept {
  if (bytes < kHugePlaneBytes) {
    ::operator delete(plane);
    return;
  }
  const size_t capacity = planeCapacityBytes(bytes);
  PlanePool& p = pool();
  {
    const std::lock_guard<std::mutex> lock(p.mutex);
    if (p.pooled_bytes + capacity <= kPooledPlaneBytes) {
      ASAN_POISON_MEMORY_REGION(plane, capacity);  // a use after free is caught
      p.free_planes.emplace(capacity, plane);
      p.pooled_bytes += capacity;
      return;
    }
  }
  ASAN_UNPOISON_MEMORY_REGION(plane, capacity);
  munmap(plane, capacity);
}

void releasePooledPlanes() {
  PlanePool& p = pool();
  const std::lock_guard<std::mutex> lock(p.mutex);
  for (const auto& [capacity, plane] : p.free_planes) {
    ASAN_UNPOISON_MEMORY_REGION(plane, capacity);
    munmap(plane, capacity);
  }
  p.free_planes.clear();
  p.pooled_bytes = 0;
}

PlaneStats planeStats() {
  PlanePool& p = pool();
  const std::lock_guard<std::mutex> lock(p.mutex);
  return {.mapped = p.mapped, .reused = p.reused, .pooled_bytes = p.pooled_bytes};
}

}  // namespace raster
