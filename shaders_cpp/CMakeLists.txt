# shaders_cpp: fragment and vertex programs as functors, one header per
# algorithm. Header-only; sees raster's fragment interface only.
add_library(penumbra_shaders INTERFACE)
add_library(penumbra::shaders ALIAS penumbra_shaders)
target_link_libraries(penumbra_shaders INTERFACE penumbra_raster)
