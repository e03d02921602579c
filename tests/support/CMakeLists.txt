# Test and bench support: Mesa's llvmpipe through OSMesa as the peer
# rasterizer, deterministic random triangle sets, render helpers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
add_library(penumbra_test_support STATIC osmesa_peer.cpp random_triangles.cpp)
target_include_directories(penumbra_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(penumbra_test_support PUBLIC penumbra_pipeline PkgConfig::OSMESA)
