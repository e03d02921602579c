# raster: the emulated GPU. Depends on GLM, oneTBB and the standard library only.
add_library(penumbra_raster
  bin.cpp
  blend_probe.cpp
  blend_target.cpp
  clip.cpp
  counters.cpp
  device.cpp
  pixel_trace.cpp
  precision_model.cpp
  primitive_stage.cpp
  sample_lanes.cpp
  setup_triangle.cpp
  state.cpp
  plane_memory.cpp
  surface.cpp
  texture.cpp)
add_library(penumbra::raster ALIAS penumbra_raster)
set_target_properties(penumbra_raster PROPERTIES EXPORT_NAME raster)
target_include_directories(penumbra_raster PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:include/penumbra>)
target_link_libraries(penumbra_raster PUBLIC penumbra_flags glm::glm TBB::tbb
                                             $<BUILD_INTERFACE:penumbra_warnings>)
