# Google Benchmark cases of raster, beside llvmpipe doing the same work.
find_package(benchmark REQUIRED)
add_executable(bench_raster bench_raster.cpp receiver_passes.cpp resolve_textured.cpp umbra_counts.cpp
  wedge_pass.cpp)
target_link_libraries(bench_raster PRIVATE penumbra_test_support benchmark::benchmark)
# One pass for callgrind: raster alone (bench/resolve_textured_once.cpp says why).
add_executable(resolve_textured_once resolve_textured_once.cpp resolve_textured.cpp)
target_link_libraries(resolve_textured_once PRIVATE penumbra_raster)
