# pipeline: scenes and meshes, per-frame geometry, technique drivers, image
# output and the programs a user runs.
add_library(penumbra_pipeline
  atomic_file.cpp
  buffer_images.cpp
  bunny_plane.cpp
  camera.cpp
  convex_solid.cpp
  coverage_tables.cpp
  data_dir.cpp
  geometry.cpp
  golden.cpp
  golden_manifest.cpp
  image_io.cpp
  json_reader.cpp
  light_emission.cpp
  light_samples.cpp
  mesh.cpp
  mesh_io.cpp
  metrics.cpp
  obj_mesh.cpp
  pass_log.cpp
  procedural_meshes.cpp
  reference.cpp
  render.cpp
  scene.cpp
  scene_geometry.cpp
  ssv_wedges.cpp
  surface_points.cpp
  techniques.cpp
  techniques/accum.cpp
  techniques/hard_sv.cpp
  techniques/no_shadows.cpp
  techniques/shadow_maps.cpp
  techniques/ssv03.cpp
  techniques/wedge02.cpp
  trace_json.cpp
  wedges.cpp)
add_library(penumbra::pipeline ALIAS penumbra_pipeline)
set_target_properties(penumbra_pipeline PROPERTIES EXPORT_NAME pipeline)
target_link_libraries(penumbra_pipeline PUBLIC penumbra_shaders nlohmann_json::nlohmann_json
                      PRIVATE draco::draco PkgConfig::OpenImageIO embree)
target_compile_definitions(penumbra_pipeline PRIVATE
  PENUMBRA_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  PENUMBRA_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/penumbra/data")

add_executable(penumbra_make_scenes tools/make_scenes.cpp)
target_link_libraries(penumbra_make_scenes PRIVATE penumbra_pipeline)

# The program a user runs.
add_executable(penumbra cli/main.cpp cli/bench_command.cpp cli/demo_command.cpp cli/golden_command.cpp cli/progress.cpp
                        cli/reference_command.cpp cli/render_command.cpp
                        cli/scene_commands.cpp)
target_link_libraries(penumbra PRIVATE penumbra_pipeline CLI11::CLI11)
target_compile_definitions(penumbra PRIVATE PENUMBRA_VERSION="${PROJECT_VERSION}")

