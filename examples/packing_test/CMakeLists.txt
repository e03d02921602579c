# A consumer of the installed penumbra package: unit-tests a counter-packing
# scheme against penumbra's emulated float32 blend unit, and pins two frames
# with golden images (EXPECT_MATCHES_GOLDEN, goldens in golden/). Built and run by
# scripts/test.sh against a fresh `cmake --install`, so the package cannot
# silently break.
cmake_minimum_required(VERSION 3.25)
project(penumbra_packing_test LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(penumbra 0.1 REQUIRED)
find_package(GTest REQUIRED)
include(GoogleTest)
enable_testing()

add_executable(packing_test base64_counters_test.cpp)
target_link_libraries(packing_test PRIVATE penumbra::shaders GTest::gtest_main)
gtest_discover_tests(packing_test)

add_executable(golden_frame_test golden_frame_test.cpp)
target_link_libraries(golden_frame_test PRIVATE penumbra::pipeline GTest::gtest_main)
target_compile_definitions(golden_frame_test PRIVATE
                           PACKING_TEST_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
gtest_discover_tests(golden_frame_test)
