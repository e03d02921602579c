# libFuzzer targets for the scene and mesh loaders, and for the whole render
# (Clang only). The loaders'
# sources are compiled into each target with coverage instrumentation; the
# suite runs each for a short, fixed number of inputs from a seed corpus of
# data/ (copied into the build, where new inputs may be added). Longer runs:
#   build/tests/fuzz/fuzz_scene build/tests/fuzz/corpus_scene -max_total_time=600
set(loader_sources
  ${PROJECT_SOURCE_DIR}/pipeline/io/atomic_file.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/scene/data_dir.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/io/image_io.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/scene/json_reader.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/geometry/light_emission.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/geometry/light_samples.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/mesh/mesh.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/mesh/mesh_io.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/scene/scene.cpp)
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

foreach(name scene mesh)
  add_executable(fuzz_${name} ${name}_fuzz.cpp ${loader_sources})
  target_compile_options(fuzz_${name} PRIVATE ${fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE ${fuzz_flags})
  target_compile_definitions(fuzz_${name} PRIVATE
    PENUMBRA_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    PENUMBRA_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/penumbra/data")
  target_link_libraries(fuzz_${name} PRIVATE penumbra_raster nlohmann_json::nlohmann_json
                        draco::draco PkgConfig::OpenImageIO)
endforeach()

file(GLOB scene_seeds ${PROJECT_SOURCE_DIR}/data/scenes/*.json)
file(GLOB mesh_seeds ${PROJECT_SOURCE_DIR}/data/meshes/*.drc ${PROJECT_SOURCE_DIR}/data/sources/*.obj
     ${CMAKE_CURRENT_SOURCE_DIR}/seeds/*)
list(FILTER mesh_seeds EXCLUDE REGEX "terrain")  # 1.2 MB: too slow a seed for a smoke run
file(COPY ${scene_seeds} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/corpus_scene)
file(COPY ${mesh_seeds} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/corpus_mesh)

# Inputs that once crashed a loader (tests/fuzz/regressions), replayed by the
# mesh target and kept in its seed corpus.
file(GLOB regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/*)
file(COPY ${regressions} DESTINATION ${CMAKE_CURRENT_BINARY_DIR}/corpus_mesh)
add_test(NAME fuzz_mesh_regressions COMMAND fuzz_mesh ${regressions})

# The smoke run: a fixed number of inputs from the seed corpus with a fixed
# seed. New inputs go to a scratch folder emptied before each run (the
# first folder libFuzzer is given), so the seed corpus never changes and
# every run does the same work.
set(PENUMBRA_FUZZ_RUNS 3000 CACHE STRING "inputs per fuzz target in the test suite")
foreach(name scene mesh)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/new_${name})
  add_test(NAME fuzz_${name}_scratch
           COMMAND ${CMAKE_COMMAND} -E rm -rf ${scratch})
  add_test(NAME fuzz_${name}_scratch_dir
           COMMAND ${CMAKE_COMMAND} -E make_directory ${scratch})
  set_tests_properties(fuzz_${name}_scratch PROPERTIES FIXTURES_SETUP fuzz_${name}_clean)
  set_tests_properties(fuzz_${name}_scratch_dir PROPERTIES FIXTURES_SETUP fuzz_${name}_dir
                       DEPENDS fuzz_${name}_scratch FIXTURES_REQUIRED fuzz_${name}_clean)
  add_test(NAME fuzz_${name}_smoke
           COMMAND fuzz_${name} ${scratch} ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name}
                   -runs=${PENUMBRA_FUZZ_RUNS} -max_len=65536 -seed=1 -print_final_stats=1)
  set_tests_properties(fuzz_${name}_smoke PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1"
                       TIMEOUT 300 FIXTURES_REQUIRED "fuzz_${name}_clean;fuzz_${name}_dir")
endforeach()

# The render fuzzer (render_fuzz.cpp): in the suite the harness is
# instrumented and the pipeline it drives is this build's own libraries (not
# compiled again with coverage: that would cost CI minutes), so it is guided
# by the harness's choices (technique, parameter, mesh kind); every finding
# is an abort of the invariants. A build with -DPENUMBRA_FUZZ_COVERAGE=ON
# instruments every library too, so the fuzzer follows the code the inputs
# reach (docs/stress.md gives the coverage of both). The smoke run renders a
# fixed number of inputs from an empty corpus with a fixed seed, full-length
# inputs from the start (-len_control=0: short ones choose little). Leaks
# are not checked: oneTBB keeps its worker pool past each input. Longer:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DPENUMBRA_FUZZ_COVERAGE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-fuzz --target fuzz_render && mkdir corpus
#   build-fuzz/tests/fuzz/fuzz_render corpus -max_len=512 -len_control=0 -max_total_time=600
add_executable(fuzz_render render_fuzz.cpp)
target_compile_options(fuzz_render PRIVATE ${fuzz_flags})
target_link_options(fuzz_render PRIVATE ${fuzz_flags})
target_link_libraries(fuzz_render PRIVATE penumbra_stress)
set(PENUMBRA_FUZZ_RENDER_RUNS 400 CACHE STRING "inputs the render fuzzer renders in the test suite")
set(render_scratch ${CMAKE_CURRENT_BINARY_DIR}/new_render)
add_test(NAME fuzz_render_scratch COMMAND ${CMAKE_COMMAND} -E rm -rf ${render_scratch})
add_test(NAME fuzz_render_scratch_dir COMMAND ${CMAKE_COMMAND} -E make_directory ${render_scratch})
set_tests_properties(fuzz_render_scratch PROPERTIES FIXTURES_SETUP fuzz_render_clean)
set_tests_properties(fuzz_render_scratch_dir PROPERTIES FIXTURES_SETUP fuzz_render_dir
                     DEPENDS fuzz_render_scratch FIXTURES_REQUIRED fuzz_render_clean)
add_test(NAME fuzz_render_smoke
         COMMAND fuzz_render ${render_scratch} -runs=${PENUMBRA_FUZZ_RENDER_RUNS} -max_len=512 -len_control=0
                 -seed=1 -print_final_stats=1)
set_tests_properties(fuzz_render_smoke PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0"
                     TIMEOUT 600 FIXTURES_REQUIRED "fuzz_render_clean;fuzz_render_dir")
