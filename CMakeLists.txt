cmake_minimum_required(VERSION 3.25)
project(penumbra VERSION 0.1.0 LANGUAGES CXX)

# penumbra: a bit-exact software GPU for the shading passes of soft-shadow
# algorithms. Libraries: raster <- shaders_cpp <- pipeline <- reference (Embree);
# tests and bench on top.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PENUMBRA_WERROR "Treat warnings as errors" OFF)
option(PENUMBRA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PENUMBRA_BUILD_TESTS "Build the test suites" ON)
option(PENUMBRA_BUILD_BENCH "Build the benchmarks" ON)
option(PENUMBRA_FUZZ_COVERAGE "Instrument every target for libFuzzer's coverage (Clang; tests/fuzz)" OFF)

# The exactness contract (DESIGN.md): IEEE binary32/64 in SSE registers,
# no FMA contraction, no fast-math. Exported with the package: penumbra's
# headers carry inline arithmetic, so a consumer compiles them the same way.
add_library(penumbra_flags INTERFACE)
set_target_properties(penumbra_flags PROPERTIES EXPORT_NAME flags)
target_compile_options(penumbra_flags INTERFACE -ffp-contract=off -fno-fast-math)
# Instruction set of the build. Results do not depend on it (no FMA
# contraction, IEEE operations lane by lane); only speed does. x86-64-v3
# (AVX2, Haswell and later) lets the 4-lane block loops run natively; use
# x86-64 for older processors.
set(PENUMBRA_ISA "x86-64-v3" CACHE STRING "x86-64 micro-architecture level (-march)")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  # SSE arithmetic: no x87 excess precision (the x86-64 default, made explicit).
  target_compile_options(penumbra_flags INTERFACE -march=${PENUMBRA_ISA} -mfpmath=sse)
endif()

# Warnings and sanitizers: this build's own targets only, never exported.
add_library(penumbra_warnings INTERFACE)
target_compile_options(penumbra_warnings INTERFACE -Wall -Wextra)
# Below AVX (PENUMBRA_ISA=x86-64) GCC notes that 32-byte vector arguments
# change the ABI; every translation unit of a build shares one -march, so
# the note says nothing about this build and would stop a -Werror one.
target_compile_options(penumbra_warnings INTERFACE -Wno-psabi)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 at -O3 reports "literal" + std::string as overlapping memcpy
  # (GCC bug 105329, fixed in 13): a false positive in libstdc++ itself.
  target_compile_options(penumbra_warnings INTERFACE -Wno-restrict)
endif()
if(PENUMBRA_WERROR)
  target_compile_options(penumbra_warnings INTERFACE -Werror)
endif()
if(PENUMBRA_SANITIZE)
  target_compile_options(penumbra_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(penumbra_warnings INTERFACE -fsanitize=address,undefined)
endif()
# The render fuzzer is guided by the code it reaches only where the
# libraries carry coverage counters too; a separate build, since the
# counters slow every other test.
if(PENUMBRA_FUZZ_COVERAGE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PENUMBRA_FUZZ_COVERAGE needs Clang (libFuzzer)")
  endif()
  target_compile_options(penumbra_warnings INTERFACE -fsanitize=fuzzer-no-link)
  target_link_options(penumbra_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(draco REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(embree 3 REQUIRED)
# OpenImageIO through pkg-config: Debian's CMake config for it names
# /usr/include/opencv4, which exists only with libopencv-dev installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)

add_subdirectory(raster)
add_subdirectory(shaders_cpp)
add_subdirectory(pipeline)

# The installed package: find_package(penumbra) gives penumbra::raster,
# penumbra::shaders and penumbra::pipeline (examples/packing_test uses it);
# find_package(penumbra COMPONENTS reference) adds penumbra::reference, the
# only target that needs Embree, from an export set of its own.
include(CMakePackageConfigHelpers)
install(TARGETS penumbra_flags penumbra_raster penumbra_shaders penumbra_pipeline
        EXPORT penumbraTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/penumbra)
install(TARGETS penumbra_reference
        EXPORT penumbraReferenceTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/penumbra)
install(DIRECTORY raster shaders_cpp pipeline DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/penumbra
        FILES_MATCHING PATTERN "*.hpp")
install(TARGETS penumbra RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Meshes and scenes (pipeline/scene/data_dir.hpp finds them here once installed).
install(DIRECTORY data/meshes data/scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/penumbra/data)
install(EXPORT penumbraTargets NAMESPACE penumbra:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/penumbra)
install(EXPORT penumbraReferenceTargets NAMESPACE penumbra:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/penumbra)
configure_package_config_file(cmake/penumbraConfig.cmake.in ${PROJECT_BINARY_DIR}/penumbraConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/penumbra)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/penumbraConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/penumbraConfig.cmake ${PROJECT_BINARY_DIR}/penumbraConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/penumbra)

if(PENUMBRA_BUILD_TESTS OR PENUMBRA_BUILD_BENCH)
  add_subdirectory(tests/support)  # the llvmpipe peer and random scenes, shared with bench/
endif()
if(PENUMBRA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PENUMBRA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
