# Synthetic volumes with analytic gradients, and the path of the small real volumes in data/.
find_package(TBB REQUIRED)
add_library(isokit_samples STATIC
  src/marschner_lobb.cpp
  src/noise.cpp
  src/sample_spec.cpp
  src/sample_volume.cpp
  src/sphere.cpp
  src/torus.cpp)
add_library(isokit::samples ALIAS isokit_samples)
target_include_directories(isokit_samples
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(isokit_samples PUBLIC isokit::core PRIVATE TBB::tbb)
target_compile_definitions(isokit_samples PRIVATE ISOKIT_SAMPLES_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
set_target_properties(isokit_samples PROPERTIES EXPORT_NAME samples)

install(TARGETS isokit_samples EXPORT isokitTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/isokit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
