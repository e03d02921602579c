# pipeline: scenes and meshes, per-frame geometry, technique drivers, image
# output and the programs a user runs.
add_library(penumbra_pipeline
  bunny_plane.cpp
  netpbm_image.cpp
  obj_mesh.cpp)
add_library(penumbra::pipeline ALIAS penumbra_pipeline)
set_target_properties(penumbra_pipeline PROPERTIES EXPORT_NAME pipeline)
target_link_libraries(penumbra_pipeline PUBLIC penumbra_shaders)
target_compile_definitions(penumbra_pipeline PRIVATE PENUMBRA_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(penumbra_demo demo_main.cpp)
target_link_libraries(penumbra_demo PRIVATE penumbra_pipeline)
