#include "pipeline/cli/warm_heap.hpp"

#include <malloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <system_error>

namespace cli {

namespace {

constexpr uintptr_t kHugePage = uintptr_t{2} << 20;

// Advice on the block's whole 2 MiB pages, then one write per 4 KiB page
// (where the kernel gives no huge page, each of those is one small fault).
void faultIn(char* block, size_t bytes) {
  const auto begin = reinterpret_cast<uintptr_t>(block);
  const size_t head = (kHugePage - begin % kHugePage) % kHugePage;
  const size_t tail = (begin + bytes) % kHugePage;
  if (bytes > head + tail) (void)madvise(block + head, bytes - head - tail, MADV_HUGEPAGE);
  for (size_t i = 0; i < bytes; i += 4096)
    block[i] = 0;
}

}  // namespace

WarmHeap::WarmHeap(size_t bytes) : bytes_(bytes) {
  // The block and the frame's scratch from the main heap (not separate
  // mappings, which are unmapped on free), and the heap not trimmed, so
  // that what is freed stays faulted in for the next allocation.
  (void)mallopt(M_MMAP_THRESHOLD, 32 << 20);
  (void)mallopt(M_TRIM_THRESHOLD, 256 << 20);
  block_ = static_cast<char*>(std::malloc(bytes_));
  if (block_ == nullptr) return;  // no warm heap; the frame faults as before
  try {
    toucher_ = std::thread([block = block_, n = bytes_] { faultIn(block, n); });
  } catch (const std::system_error&) {
    // No thread to spare: the block is freed cold, and the frame faults as before.
  }
}

WarmHeap::~WarmHeap() {
  ready();
}

void WarmHeap::ready() {
  if (toucher_.joinable()) toucher_.join();
  std::free(block_);
  block_ = nullptr;
}

}  // namespace cli
