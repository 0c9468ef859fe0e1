# The isokit command: wires the pieces, holds no algorithm.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(TBB REQUIRED)
# Everything but the --mpi entry point, shared by isokit and isokit-mpi.
add_library(isokit_cli OBJECT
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
  compare_report.cpp
  decimate_options.cpp
  options.cpp
  progress.cpp
  report.cpp
  response_plot.cpp
  scene_options.cpp
  stream_cli.cpp
  view_options.cpp)
target_link_libraries(isokit_cli PUBLIC isokit::extract isokit::samples isokit::render CLI11::CLI11
  nlohmann_json::nlohmann_json TBB::tbb)

# extract/points --mpi. The MPI driver lives in isokit-mpi, the same command linked with OpenMPI;
# isokit itself, what every other command runs, does not load OpenMPI's libraries (issue 16:
# start-up and resident memory) and hands a --mpi rank over to isokit-mpi (mpi_handover.cpp).
# Without ISOKIT_MPI, --mpi is refused as bad usage (mpi_unavailable.cpp).
if(ISOKIT_MPI)
  add_executable(isokit main.cpp mpi_handover.cpp)
  add_executable(isokit-mpi main.cpp mpi_extract.cpp)
  target_link_libraries(isokit-mpi PRIVATE isokit_cli isokit::mpi)
  add_dependencies(isokit isokit-mpi)  # a build of isokit has its --mpi ranks' program
  install(TARGETS isokit-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  add_executable(isokit main.cpp mpi_unavailable.cpp)
endif()
target_link_libraries(isokit PRIVATE isokit_cli)

install(TARGETS isokit EXPORT isokitTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
