# pipeline: scenes and meshes, per-frame geometry, the technique drivers,
# golden images, image output (penumbra::pipeline, no Embree), the Embree
# reference and error metrics (penumbra::reference), and the programs a user
# runs. Each folder is one room; docs/architecture.md says where a file goes.
add_library(penumbra_pipeline
  scene/bunny_plane.cpp
  scene/camera.cpp
  scene/data_dir.cpp
  scene/json_reader.cpp
  scene/scene.cpp
  mesh/mesh.cpp
  mesh/mesh_io.cpp
  mesh/obj_mesh.cpp
  mesh/procedural_meshes.cpp
  geometry/convex_solid.cpp
  geometry/light_emission.cpp
  geometry/light_samples.cpp
  geometry/sample_pattern.cpp
  geometry/silhouettes.cpp
  geometry/volume_counts.cpp
  geometry/wedge_bounds.cpp
  frame/pass_log.cpp
  frame/render.cpp
  frame/scene_geometry.cpp
  frame/frame_id.cpp
  frame/technique.cpp
  passes/cube_shadow_maps.cpp
  passes/pass_states.cpp
  passes/shadow_volumes.cpp
  passes/surface_ids.cpp
  techniques/registry.cpp
  techniques/none/none.cpp
  techniques/hard_sv/hard_sv.cpp
  techniques/hard_sm/hard_sm.cpp
  techniques/accum/accum.cpp
  techniques/flood04/coverage_texture.cpp
  techniques/flood04/flood04.cpp
  techniques/flood04/flood04_exact.cpp
  techniques/flood04/flood_frame.cpp
  techniques/flood04/flood_options.cpp
  techniques/ssoc07/distortion_edges.cpp
  techniques/ssoc07/ssoc07.cpp
  techniques/ssoc07/ssoc07_exact.cpp
  techniques/ssoc07/ssoc_cube.cpp
  techniques/ssoc07/ssoc_options.cpp
  techniques/wedge02/penumbra_wedges.cpp
  techniques/wedge02/wedge02.cpp
  techniques/wedge02/wedge02_exact.cpp
  techniques/dcs08/counter_layout.cpp
  techniques/dcs08/dcs08.cpp
  techniques/dcs08/dcs08_exact.cpp
  techniques/dcs08/dcs_edges.cpp
  techniques/dcs08/dcs_tables.cpp
  techniques/dcs08/opacity_units.cpp
  techniques/ssv03/coverage_tables.cpp
  techniques/ssv03/ssv03.cpp
  techniques/ssv03/ssv03_exact.cpp
  techniques/ssv03/ssv_wedges.cpp
  golden/golden.cpp
  golden/golden_manifest.cpp
  golden/golden_report.cpp
  io/atomic_file.cpp
  io/buffer_images.cpp
  io/image_io.cpp
  io/heat_legend.cpp
  io/sheet_labels.cpp
  io/trace_json.cpp)
# The commit of the build, refreshed at every build (build_info.hpp).
set(PENUMBRA_BUILD_INFO "${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp")
add_custom_target(penumbra_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
          -DOUT=${PENUMBRA_BUILD_INFO} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${PENUMBRA_BUILD_INFO}
  COMMENT "penumbra build info"
  VERBATIM)
target_sources(penumbra_pipeline PRIVATE ${PENUMBRA_BUILD_INFO})
add_dependencies(penumbra_pipeline penumbra_build_info)
add_library(penumbra::pipeline ALIAS penumbra_pipeline)
set_target_properties(penumbra_pipeline PROPERTIES EXPORT_NAME pipeline)
target_link_libraries(penumbra_pipeline PUBLIC penumbra_shaders nlohmann_json::nlohmann_json
                      PRIVATE draco::draco PkgConfig::OpenImageIO)
target_compile_definitions(penumbra_pipeline PRIVATE
  PENUMBRA_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  PENUMBRA_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/penumbra/data")

# The ground truth and the error metrics: the one library that links Embree.
add_library(penumbra_reference
  reference/metrics.cpp
  reference/ray_start.cpp
  reference/reference.cpp
  reference/surface_points.cpp)
add_library(penumbra::reference ALIAS penumbra_reference)
set_target_properties(penumbra_reference PROPERTIES EXPORT_NAME reference)
target_link_libraries(penumbra_reference PUBLIC penumbra_pipeline
                      PRIVATE PkgConfig::OpenImageIO embree)

# The stress suite: adversarial cases, their checks and report (penumbra stress).
add_library(penumbra_stress
  stress/stability_curves.cpp
  stress/stress_cases.cpp
  stress/stress_report.cpp
  stress/stress_run.cpp)
target_link_libraries(penumbra_stress PUBLIC penumbra_reference)

add_executable(penumbra_make_scenes tools/make_scenes.cpp)
target_link_libraries(penumbra_make_scenes PRIVATE penumbra_pipeline)

# The program a user runs.
add_executable(penumbra cli/main.cpp cli/bench_command.cpp cli/compare_command.cpp cli/demo_command.cpp cli/golden_command.cpp cli/progress.cpp
                        cli/reference_command.cpp cli/render_command.cpp
                        cli/scene_commands.cpp cli/stress_command.cpp cli/warm_heap.cpp)
target_link_libraries(penumbra PRIVATE penumbra_stress CLI11::CLI11)
