# The library: volumes, readers, gradient filters, marching/dividing cubes, export, metrics.
# One static library per module so that a module builds and tests on its own; isokit::extract is
# all of them together. Each module lists its sources and finds the packages it uses itself.
function(isokit_module name)
  add_library(isokit_${name} STATIC ${ARGN})
  add_library(isokit::${name} ALIAS isokit_${name})
  target_include_directories(isokit_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(isokit_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
endfunction()

# Volumes, meshes, errors, atomic files, histograms: what every module shares. isokit/version.hpp
# is generated from project(VERSION).
isokit_module(core
  src/angular_error.cpp
  src/atomic_file.cpp
  src/histogram.cpp
  src/mesh.cpp
  src/otsu_threshold.cpp
  src/mesh_components.cpp
  src/openmesh/openmesh_library.cpp
  src/uninitialized_buffer.cpp
  src/volume.cpp
  src/world_frame.cpp)
configure_file(include/isokit/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/isokit/version.hpp @ONLY)
target_include_directories(isokit_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
find_package(TBB REQUIRED)
target_link_libraries(isokit_core PRIVATE TBB::tbb ${CMAKE_DL_LIBS})  # value_range's parallel pass; the plug-in loader
target_compile_definitions(isokit_core PRIVATE ISOKIT_PLUGIN_INSTALL_DIR="${ISOKIT_PLUGIN_INSTALL_DIR}"
  ISOKIT_PLUGIN_RELATIVE_DIR="${ISOKIT_PLUGIN_RELATIVE_DIR}" ISOKIT_PLUGIN_FROM_PYTHON_DIR="${ISOKIT_PLUGIN_FROM_PYTHON_DIR}")

# isokit-openmesh.so: OBJ/OFF writing and the openmesh decimator, loaded by the modules that need
# them on first use (src/openmesh/openmesh_plugin.hpp), so that no other process maps OpenMesh.
find_package(OpenMesh REQUIRED)
add_library(isokit_openmesh MODULE src/openmesh/openmesh_plugin.cpp)
set_target_properties(isokit_openmesh PROPERTIES PREFIX "" OUTPUT_NAME isokit-openmesh
  LIBRARY_OUTPUT_DIRECTORY ${ISOKIT_PLUGIN_BUILD_DIR} CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(isokit_openmesh PRIVATE isokit::core OpenMeshCore OpenMeshTools)
target_link_options(isokit_openmesh PRIVATE LINKER:--exclude-libs,ALL)
install(TARGETS isokit_openmesh LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/isokit)

find_package(ZLIB REQUIRED)
isokit_module(io
  src/io/axis_frame.cpp
  src/io/byte_swap.cpp
  src/io/data_file_path.cpp
  src/io/gzip_inflate.cpp
  src/io/header_lines.cpp
  src/io/input_file.cpp
  src/io/metaimage_reader.cpp
  src/io/nifti_reader.cpp
  src/io/nrrd_reader.cpp
  src/io/nrrd_type.cpp
  src/io/nrrd_writer.cpp
  src/io/raw_reader.cpp
  src/io/read_volume.cpp
  src/io/slice_pattern.cpp
  src/io/slice_stack_reader.cpp
  src/io/text_fields.cpp
  src/io/text_voxels.cpp
  src/io/voxel_data.cpp)
target_link_libraries(isokit_io PUBLIC isokit::core PRIVATE ZLIB::ZLIB TBB::tbb)

isokit_module(gradient
  src/gradient/auto_filter.cpp
  src/gradient/bessel_i0.cpp
  src/gradient/filter.cpp
  src/gradient/filter_risk.cpp
  src/gradient/risk/bias_floor.cpp
  src/gradient/risk/box_evaluator.cpp
  src/gradient/risk/box_smoothing.cpp
  src/gradient/risk/face_groups.cpp
  src/gradient/risk/mean_angle_table.cpp
  src/gradient/risk/reference_derivative.cpp
  src/gradient/risk/rounding_bootstrap.cpp
  src/gradient/risk/selection_table.cpp
  src/gradient/surface_vertices.cpp
  src/gradient/frequency_response.cpp
  src/gradient/gradient_field.cpp
  src/gradient/kaiser_window.cpp
  src/gradient/kernel_designs.cpp
  src/gradient/noise_estimate.cpp)
target_link_libraries(isokit_gradient PUBLIC isokit::core PRIVATE TBB::tbb)

# The marching-cubes case table is derived at build time: case_table_generator runs the derivation
# (case_table.cpp) and writes the table as constant data, so no process spends the derivation's
# 15-20 ms at start. The derivation is a library of its own for the generator and the test that
# compares the two.
add_library(isokit_case_table_derivation STATIC src/surface/case_table.cpp)
target_include_directories(isokit_case_table_derivation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
add_executable(case_table_generator src/surface/case_table_generator.cpp)
target_link_libraries(case_table_generator PRIVATE isokit_case_table_derivation)
set(ISOKIT_CASE_TABLE_DATA ${CMAKE_CURRENT_BINARY_DIR}/case_table_data.cpp)
add_custom_command(OUTPUT ${ISOKIT_CASE_TABLE_DATA} COMMAND case_table_generator ${ISOKIT_CASE_TABLE_DATA}
  DEPENDS case_table_generator COMMENT "Deriving the marching-cubes case table" VERBATIM)
set_source_files_properties(${ISOKIT_CASE_TABLE_DATA} PROPERTIES
  INCLUDE_DIRECTORIES ${CMAKE_CURRENT_SOURCE_DIR}/src/surface)

isokit_module(surface
  ${ISOKIT_CASE_TABLE_DATA}
  src/surface/close_handles.cpp
  src/surface/dividing_cubes.cpp
  src/surface/dividing_cubes_subdivisions.cpp
  src/surface/marching_cubes.cpp
  src/surface/triangle_cells.cpp)
target_link_libraries(isokit_surface PUBLIC isokit::gradient PRIVATE TBB::tbb)

# Measurements that run whole extractions (the filter benchmark): above surface, so no cycle.
isokit_module(metrics
  src/metrics/filter_benchmark.cpp
  src/metrics/filter_comparison.cpp
  src/metrics/normal_error.cpp)
target_link_libraries(isokit_metrics PUBLIC isokit::surface)

isokit_module(export
  src/export/draco_decoder.cpp
  src/export/draco_encoder.cpp
  src/export/export_options.cpp
  src/export/geometry_view.cpp
  src/export/gltf_frame.cpp
  src/export/gltf_reader.cpp
  src/export/gltf_writer.cpp
  src/export/mesh_io.cpp
  src/export/meshopt_decoder.cpp
  src/export/meshopt_encoder.cpp
  src/export/openmesh_io.cpp
  src/export/ply_reader.cpp
  src/export/ply_writer.cpp
  src/export/scene.cpp)
# io for its binary input layer (src/io/input_file.hpp), shared by the mesh readers.
target_link_libraries(isokit_export PUBLIC isokit::core PRIVATE isokit::io)
include(${CMAKE_CURRENT_SOURCE_DIR}/export_deps.cmake)

# Baking support: texture atlas, MikkTSpace tangents, decimation, the normal-map bake.
find_package(meshoptimizer REQUIRED)
isokit_module(bake
  src/bake/atlas.cpp
  src/bake/bake_figures.cpp
  src/bake/bake_pipeline.cpp
  src/bake/decimate.cpp
  src/bake/edge_collapse.cpp
  src/bake/normal_map_bake.cpp
  src/bake/tangents.cpp)
target_link_libraries(isokit_bake PUBLIC isokit::core isokit::gradient isokit::surface isokit::metrics
  PRIVATE meshoptimizer::meshoptimizer TBB::tbb)
target_include_directories(isokit_bake PRIVATE ${STB_INCLUDE_DIR})
add_dependencies(isokit_bake isokit_openmesh)  # what links bake can run the openmesh decimator

# Out-of-core and blocked extraction: plane sources, the slab sweep, streamed PLY, part files.
isokit_module(stream
  src/stream/part_file.cpp
  src/stream/plane_source.cpp
  src/stream/ply_sink.cpp
  src/stream/slab_plan.cpp
  src/stream/stream_extract.cpp)
target_link_libraries(isokit_stream PUBLIC isokit::surface isokit::export isokit::io
  PRIVATE TBB::tbb ZLIB::ZLIB nlohmann_json::nlohmann_json)

# The MPI driver (ISOKIT_MPI): ranks split the slab engine's cell rows and write one file with
# collective MPI-IO. Built only on request, used by the command, not part of isokit::extract (so the
# installed package needs no MPI).
if(ISOKIT_MPI)
  set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only; OpenMPI's C++ bindings are deprecated
  find_package(MPI REQUIRED COMPONENTS CXX)
  isokit_module(mpi
    src/mpi/mpi_ply_sink.cpp
    src/mpi/mpi_extract.cpp)
  target_link_libraries(isokit_mpi PUBLIC isokit::stream MPI::MPI_CXX)
endif()

add_library(isokit_extract INTERFACE)
add_library(isokit::extract ALIAS isokit_extract)
set_target_properties(isokit_extract PROPERTIES EXPORT_NAME extract)
target_link_libraries(isokit_extract INTERFACE isokit::core isokit::io isokit::gradient isokit::surface isokit::metrics isokit::export isokit::bake isokit::stream)

install(TARGETS isokit_core isokit_io isokit_gradient isokit_surface isokit_metrics isokit_export isokit_bake isokit_stream
  isokit_extract
  EXPORT isokitTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/isokit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/isokit/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isokit)
