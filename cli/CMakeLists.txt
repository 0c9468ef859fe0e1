# The isokit command: wires the pieces, holds no algorithm.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TBB REQUIRED)
add_executable(isokit
  auto_gradient.cpp
  bench_plot.cpp
  cmd_bake.cpp
  cmd_bench.cpp
  cmd_compare.cpp
  cmd_extract.cpp
  cmd_filter.cpp
  cmd_info.cpp
  cmd_merge.cpp
  cmd_plan.cpp
  cmd_points.cpp
  cmd_render.cpp
  file_surfaces.cpp
  main.cpp
  compare_report.cpp
  decimate_options.cpp
  options.cpp
  progress.cpp
  report.cpp
  response_plot.cpp
  scene_options.cpp
  stream_cli.cpp
  view_options.cpp)
# extract --mpi: the MPI driver, or its refusal in a build without it.
if(ISOKIT_MPI)
  target_sources(isokit PRIVATE mpi_extract.cpp)
  target_link_libraries(isokit PRIVATE isokit::mpi)
else()
  target_sources(isokit PRIVATE mpi_unavailable.cpp)
endif()
target_link_libraries(isokit PRIVATE isokit::extract isokit::samples isokit::render CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)

install(TARGETS isokit EXPORT isokitTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
