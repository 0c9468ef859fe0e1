# The Embree 3 preview renderer. It knows meshes and points, never volumes.
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
add_library(isokit_render STATIC
  src/camera.cpp
  src/color.cpp
  src/colormap.cpp
  src/difference.cpp
  src/embree_device.cpp
  src/embree_library.cpp
  src/embree_scene.cpp
  src/grid.cpp
  src/image.cpp
  src/legend.cpp
  src/normal_image.cpp
  src/normal_map.cpp
  src/plot.cpp
  src/point_spacing.cpp
  src/render.cpp
  src/report.cpp
  src/shading.cpp
  src/text.cpp)
add_library(isokit::render ALIAS isokit_render)
target_include_directories(isokit_render
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${STB_INCLUDE_DIR})
# Embree's headers at build time, its library only when a Device is first made (embree_library.hpp):
# the commands that never render do not load it.
target_include_directories(isokit_render SYSTEM PRIVATE $<TARGET_PROPERTY:embree,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(isokit_render PRIVATE ISOKIT_EMBREE_SONAME="$<TARGET_SONAME_FILE_NAME:embree>"
  ISOKIT_EMBREE_FILE="$<TARGET_FILE:embree>")
target_link_libraries(isokit_render PUBLIC isokit::core PRIVATE TBB::tbb ${CMAKE_DL_LIBS})
# Sanitizer builds link Embree instead: LeakSanitizer misreads the dynamic TLS that a dlopen'd
# Embree gives TBB's worker threads (its tracer crashes at exit, LLVM's DTLS tracking), while a
# linked one uses static TLS. Only the binding differs (embree_library.cpp).
if(ISOKIT_SANITIZE)
  target_link_libraries(isokit_render PRIVATE embree)
  target_compile_definitions(isokit_render PRIVATE ISOKIT_EMBREE_LINKED)
endif()
set_target_properties(isokit_render PROPERTIES EXPORT_NAME render)

install(TARGETS isokit_render EXPORT isokitTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/isokit DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
