# One Catch2 executable per module (sources in tests/<module>/), so each builds and runs alone.
find_package(Catch2 2 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(TBB REQUIRED)

add_library(isokit_catch_main OBJECT catch_main.cpp)
target_link_libraries(isokit_catch_main PUBLIC Catch2::Catch2)
include(Catch)

set(ISOKIT_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# isokit_test(NAME SOURCES... LIBS libraries...): test_NAME from tests/NAME/<source>.
function(isokit_test name)
  cmake_parse_arguments(PARSE_ARGV 1 _t "" "" "LIBS")
  list(TRANSFORM _t_UNPARSED_ARGUMENTS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/${name}/)
  add_executable(test_${name} ${_t_UNPARSED_ARGUMENTS} $<TARGET_OBJECTS:isokit_catch_main>)
  target_link_libraries(test_${name} PRIVATE Catch2::Catch2 ${_t_LIBS})
  target_compile_definitions(test_${name} PRIVATE
    ISOKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ISOKIT_BINARY_DIR="${PROJECT_BINARY_DIR}"
    ISOKIT_CLI="$<TARGET_FILE:isokit>")
  catch_discover_tests(test_${name} TEST_PREFIX "${name}: " PROPERTIES TIMEOUT 600)
endfunction()

isokit_test(io
  mapped_read_test.cpp
  metaimage_reader_test.cpp
  nifti_reader_test.cpp
  nrrd_reader_test.cpp
  nrrd_round_trip_test.cpp
  raw_and_slices_test.cpp
  read_volume_test.cpp
  real_samples_test.cpp
  teem_files_test.cpp
  test_regression_fuzz.cpp
  LIBS isokit::io isokit::samples TBB::tbb)
isokit_test(samples
  test_analytic_gradients.cpp
  test_noise.cpp
  test_sample_spec.cpp
  test_sample_volumes.cpp
  test_torus_frequencies.cpp
  LIBS isokit::samples isokit::gradient TBB::tbb)
isokit_test(gradient
  test_auto_filter.cpp
  test_gradient_field.cpp
  test_kernels.cpp
  test_normal_errors.cpp
  test_torus_accuracy.cpp
  LIBS isokit::gradient isokit::samples isokit::surface isokit::metrics TBB::tbb)
isokit_test(surface
  test_dividing_cubes.cpp
  test_dividing_cubes_export.cpp
  test_marching_cubes.cpp
  test_marching_cubes_topology.cpp
  test_triangle_cells.cpp
  test_world_frame.cpp
  LIBS isokit::surface isokit::samples isokit::export isokit_case_table_derivation)
isokit_test(stream
  test_plane_source.cpp
  test_slab_engine.cpp
  LIBS isokit::surface isokit::samples isokit::stream)
isokit_test(export
  test_corruption.cpp
  test_failures.cpp
  test_gltf.cpp
  test_openmesh.cpp
  test_ply.cpp
  test_scene.cpp
  tinygltf_implementation.cpp
  LIBS isokit::export isokit::samples isokit::surface nlohmann_json::nlohmann_json OpenMeshCore)
# tinygltf, compiled once in tests/export/tinygltf_implementation.cpp from libtinygltf-dev's header:
# Debian ships it twice, as libtinygltf.so and as a private copy inside libdraco.so, so linking
# either shared library next to the header's implementation would give two definitions of every
# tinygltf function. We take only the include directory and link draco statically ("export: one
# tinygltf" checks the binary).
find_package(TinyGLTF REQUIRED)
find_package(draco REQUIRED)
if(TARGET test_export)
  get_target_property(_isokit_tinygltf_inc TinyGLTF::TinyGLTF INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT _isokit_tinygltf_inc)
    find_path(_isokit_tinygltf_inc tiny_gltf.h REQUIRED)
  endif()
  target_include_directories(test_export PRIVATE ${_isokit_tinygltf_inc})
  target_link_libraries(test_export PRIVATE draco::draco_static nlohmann_json::nlohmann_json)
endif()
isokit_test(render
  test_render_extracted.cpp
  test_render_image.cpp
  test_render_normal_map.cpp
  test_render_sphere.cpp
  LIBS isokit::render isokit::export isokit::samples isokit::surface isokit::bake)
isokit_test(bake
  test_atlas.cpp
  test_decimate.cpp
  test_normal_map_bake.cpp
  test_tangents.cpp
  LIBS isokit::bake isokit::samples isokit::surface isokit::export)
isokit_test(cli
  test_auto_cli.cpp
  test_bad_input.cpp
  test_bench_cli.cpp
  test_cli_extract.cpp
  test_cli_info_filter.cpp
  test_cli_bake.cpp
  test_cli_decimate.cpp
  test_cli_world.cpp
  test_front_ends_agree.cpp
  test_otsu.cpp
  test_scene_cli.cpp
  LIBS isokit::core isokit::export isokit::bake nlohmann_json::nlohmann_json)
add_dependencies(test_cli isokit)

# Scripted tests (validators, browsers, CLI end to end) live in tests/scripts.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/scripts.cmake OPTIONAL)
