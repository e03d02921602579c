# shaders_cpp: fragment and vertex programs as functors, one header per
# algorithm. Header-only; sees raster's fragment interface only.
add_library(penumbra_shaders INTERFACE)
add_library(penumbra::shaders ALIAS penumbra_shaders)
set_target_properties(penumbra_shaders PROPERTIES EXPORT_NAME shaders)
target_link_libraries(penumbra_shaders INTERFACE penumbra_raster)
