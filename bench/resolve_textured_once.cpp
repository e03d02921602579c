// frame/resolve_textured's pass drawn N times (argument 1, default 1) on one
// worker thread, outside Google Benchmark and OpenImageIO, for instruction
// counts that noise cannot move:
//   valgrind --tool=callgrind build/bench/resolve_textured_once 1
// Exit status 1 where the quad drew nothing.
#include <cstdio>
#include <cstdlib>

#include "bench/resolve_textured.hpp"

int main(int argc, char** argv) {
  const int draws = argc > 1 ? std::atoi(argv[1]) : 1;
  bench::ResolveTexturedPass pass;
  raster::Device d({.threads = 1});
  for (int k = 0; k < draws; ++k)
    pass.draw(d);
  if (!pass.drew()) {
    std::fprintf(stderr, "resolve_textured_once: the quad was not drawn\n");
    return 1;
  }
  return 0;
}
