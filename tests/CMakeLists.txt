# Test suites by folder, run by CTest. The llvmpipe cross-checks need OSMesa.
find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

add_executable(raster_tests
  raster/bad_input_test.cpp
  raster/blend_property_test.cpp
  raster/blend_test.cpp
  raster/convert_test.cpp
  raster/clip_test.cpp
  raster/counters_test.cpp
  raster/depth_test.cpp
  raster/determinism_test.cpp
  raster/early_tests_block_test.cpp
  raster/fill_rule_test.cpp
  raster/fragment_lanes_test.cpp
  raster/float_counters_test.cpp
  raster/golden_hash_test.cpp
  raster/interpolation_test.cpp
  raster/packing_test.cpp
  raster/pixel_trace_test.cpp
  raster/plane_memory_test.cpp
  raster/sample_lanes_test.cpp
  raster/snapping_test.cpp
  raster/stencil_test.cpp
  raster/surface_clear_test.cpp
  raster/texture_test.cpp
  raster/unorm8_lanes_test.cpp
  raster/watertight_property_test.cpp)
target_link_libraries(raster_tests PRIVATE penumbra_test_support GTest::gtest_main rapidcheck rapidcheck_gtest)
gtest_discover_tests(raster_tests DISCOVERY_TIMEOUT 60)

add_executable(llvmpipe_crosscheck_tests raster/llvmpipe_crosscheck_test.cpp raster/llvmpipe_blend_crosscheck_test.cpp raster/llvmpipe_late_tests_crosscheck_test.cpp
  raster/llvmpipe_float_blend_crosscheck_test.cpp raster/llvmpipe_texture_crosscheck_test.cpp)
target_link_libraries(llvmpipe_crosscheck_tests PRIVATE penumbra_test_support GTest::gtest_main)
gtest_discover_tests(llvmpipe_crosscheck_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "LP_NUM_THREADS=2")

add_executable(pipeline_tests
  pipeline/baselines_test.cpp
  pipeline/cli_test.cpp
  pipeline/dcs08_test.cpp
  pipeline/flood04_test.cpp
  pipeline/ssoc07_test.cpp
  pipeline/deterministic_math_test.cpp
  pipeline/exact_twin_test.cpp
  pipeline/geometry_test.cpp
  pipeline/generator_test.cpp
  pipeline/golden_test.cpp
  pipeline/image_io_test.cpp
  pipeline/mesh_io_test.cpp
  pipeline/pass_log_test.cpp
  pipeline/reference_test.cpp
  pipeline/render_test.cpp
  pipeline/scene_test.cpp
  pipeline/ssv03_precision_test.cpp
  pipeline/ssv03_test.cpp
  pipeline/textured_light_test.cpp
  pipeline/wedge_test.cpp)
target_link_libraries(pipeline_tests PRIVATE penumbra_reference penumbra_test_support GTest::gtest_main)
target_compile_definitions(pipeline_tests PRIVATE PENUMBRA_CLI="$<TARGET_FILE:penumbra>"
                           PENUMBRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           PENUMBRA_MAKE_SCENES="$<TARGET_FILE:penumbra_make_scenes>")
add_dependencies(pipeline_tests penumbra penumbra_make_scenes)
gtest_discover_tests(pipeline_tests DISCOVERY_TIMEOUT 60)

# The stress suite's invariants over random scenes (rapidcheck), a few
# scenes a property with a fixed seed; RC_PARAMS="max_success=500" for more.
add_executable(stress_tests pipeline/stress_invariants_test.cpp)
target_link_libraries(stress_tests PRIVATE penumbra_stress GTest::gtest_main rapidcheck rapidcheck_gtest)
gtest_discover_tests(stress_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=25 seed=1")

if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_subdirectory(fuzz)
endif()

# penumbra's own goldens (data/golden): one hash for every compiler,
# optimisation level and thread count. Each suite of scripts/test.sh runs
# both; a mismatch leaves actual/expected/diff/heat images in golden-report-*.
# The longest tests of a suite (4-5 minutes each under -O0 and ASan) carry a
# COST, so a fresh build's ctest -j starts them first instead of leaving
# them for a tail on one core.
foreach(threads 1 0)
  add_test(NAME golden_check_threads_${threads}
           COMMAND penumbra golden check ${PROJECT_SOURCE_DIR}/data/golden --threads ${threads}
                   --quiet --report ${CMAKE_BINARY_DIR}/golden-report-${threads})
  set_tests_properties(golden_check_threads_${threads} PROPERTIES COST 300)
endforeach()

# The stress suite's smoke run: its quick cases through every technique's
# default and twin at 48 x 48; exit 1 on a broken invariant.
add_test(NAME stress_quick_smoke
         COMMAND penumbra stress --quick --quiet --out ${CMAKE_BINARY_DIR}/stress-quick --cache "")
set_tests_properties(stress_quick_smoke PROPERTIES COST 100)
# The stability curves' smoke run (3 points an axis at 32 x 32) and their plot.
add_test(NAME stress_curves_smoke
         COMMAND penumbra stress --curves --quick --quiet --out ${CMAKE_BINARY_DIR}/stress-curves
                 --cache "")
set_tests_properties(stress_curves_smoke PROPERTIES FIXTURES_SETUP stress_curves)

# The bench's smoke run: the built-in --quick sweep (figures not asserted).
add_test(NAME bench_quick_smoke
         COMMAND penumbra bench --quick --quiet --out ${CMAKE_BINARY_DIR}/bench-quick --cache "")
set_tests_properties(bench_quick_smoke PROPERTIES FIXTURES_SETUP bench_quick_results)

# bench/plot.py: its Pareto front on hand-made points, then the smoke run's
# plot (PNG and SVG) through Debian's matplotlib. The system python, where
# apt put matplotlib, before any other on PATH.
find_program(PENUMBRA_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(PENUMBRA_PYTHON3 NAMES python3)
if(NOT PENUMBRA_PYTHON3)
  message(FATAL_ERROR "python3 not found: the bench plot tests need it (scripts/setup.sh installs python3-matplotlib)")
endif()
add_test(NAME bench_plot_self_test COMMAND ${PENUMBRA_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/plot.py --self-test)
add_test(NAME bench_plot_smoke
         COMMAND ${PENUMBRA_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/plot.py
                 ${CMAKE_BINARY_DIR}/bench-quick/results.csv)
set_tests_properties(bench_plot_smoke PROPERTIES FIXTURES_REQUIRED bench_quick_results)
# bench/scale.py: its slope fits on hand-made points, then a small sweep of
# each axis through the real binary and the log-log plot of both.
add_test(NAME bench_scale_self_test COMMAND ${PENUMBRA_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/scale.py --self-test)
add_test(NAME bench_scale_smoke_pixels
         COMMAND ${PENUMBRA_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/scale.py pixels
                 --techniques none hard-sv --sizes 32 64 --repeat 2
                 --bin $<TARGET_FILE:penumbra> --out ${CMAKE_BINARY_DIR}/scale-smoke)
add_test(NAME bench_scale_smoke_triangles
         COMMAND ${PENUMBRA_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/scale.py triangles
                 --techniques none hard-sv --grids 1 2 --size 32 --repeat 2
                 --bin $<TARGET_FILE:penumbra> --out ${CMAKE_BINARY_DIR}/scale-smoke)
set_tests_properties(bench_scale_smoke_pixels bench_scale_smoke_triangles
                     PROPERTIES FIXTURES_SETUP scale_smoke)
add_test(NAME bench_scale_smoke_plot
         COMMAND ${PENUMBRA_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/scale.py plot ${CMAKE_BINARY_DIR}/scale-smoke)
set_tests_properties(bench_scale_smoke_plot PROPERTIES FIXTURES_REQUIRED scale_smoke)
add_test(NAME stress_curves_plot_self_test
         COMMAND ${PENUMBRA_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/plot_curves.py --self-test)
add_test(NAME stress_curves_plot_smoke
         COMMAND ${PENUMBRA_PYTHON3} ${PROJECT_SOURCE_DIR}/bench/plot_curves.py
                 ${CMAKE_BINARY_DIR}/stress-curves/curves.csv)
set_tests_properties(stress_curves_plot_smoke PROPERTIES FIXTURES_REQUIRED stress_curves)
