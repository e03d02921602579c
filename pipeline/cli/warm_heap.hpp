// The first frame of a process without its page faults: a render's frame
// allocates a few megabytes of scratch (the primitive stage's setup arrays,
// the bins, the vertex buffers) that glibc takes from memory the process has
// never touched, and on this project's virtual machine a 4 KiB page fault
// costs about 8 us (bench_raster's memory/first_touch), so the first frame
// paid about 4 ms that later frames, reusing the heap, do not (bench/README.md,
// "Session 25"). WarmHeap, made before the scene loads, takes a block of the
// main heap, has a thread fault it in on transparent huge pages (one fault
// per 2 MiB, about 30 times cheaper a byte) while the scene loads, and frees
// it into the heap, which keeps it: the frame's allocations then land on
// pages already there. Speed only: no byte of any result depends on where the
// heap's memory came from.
#pragma once

#include <cstddef>
#include <thread>

namespace cli {

class WarmHeap {
 public:
  explicit WarmHeap(size_t bytes = size_t{16} << 20);
  ~WarmHeap();  // ready(), if it was not called
  WarmHeap(const WarmHeap&) = delete;
  WarmHeap& operator=(const WarmHeap&) = delete;
  // Waits for the faulting thread and frees the block into the heap.
  void ready();

 private:
  char* block_ = nullptr;
  size_t bytes_ = 0;
  std::thread toucher_;
};

}  // namespace cli
