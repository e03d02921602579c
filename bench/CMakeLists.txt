# Google Benchmark cases of raster, beside llvmpipe doing the same work.
find_package(benchmark REQUIRED)
add_executable(bench_raster bench_raster.cpp wedge_pass.cpp)
target_link_libraries(bench_raster PRIVATE penumbra_test_support benchmark::benchmark)
