# The library: volumes, readers, gradient filters, marching/dividing cubes, export, metrics.
# One static library per module so that a module builds and tests on its own; isokit::extract is
# all of them together.
function(isokit_module name dir)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${dir})
  if(NOT _src)  # a module still being written: keep the target so the rest configures
    set(_src ${CMAKE_CURRENT_BINARY_DIR}/empty_${name}.cpp)
    file(WRITE ${_src} "")
  endif()
  add_library(isokit_${name} STATIC ${_src})
  add_library(isokit::${name} ALIAS isokit_${name})
  target_include_directories(isokit_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  set_target_properties(isokit_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

isokit_module(core "*.cpp")

isokit_module(io "io/*.cpp")
target_link_libraries(isokit_io PUBLIC isokit::core PRIVATE ZLIB::ZLIB)

isokit_module(gradient "gradient/*.cpp")
target_link_libraries(isokit_gradient PUBLIC isokit::core)

isokit_module(surface "surface/*.cpp")
target_link_libraries(isokit_surface PUBLIC isokit::gradient TBB::tbb)

# Measurements that run whole extractions (the filter benchmark): above surface, so no cycle.
isokit_module(metrics "metrics/*.cpp")
target_link_libraries(isokit_metrics PUBLIC isokit::surface)

isokit_module(export "export/*.cpp")
target_link_libraries(isokit_export PUBLIC isokit::core)
include(${CMAKE_CURRENT_SOURCE_DIR}/export_deps.cmake OPTIONAL)

# Baking support: texture atlas, MikkTSpace tangents, decimation, the normal-map bake.
isokit_module(bake "bake/*.cpp")
target_link_libraries(isokit_bake PUBLIC isokit::core isokit::gradient isokit::surface isokit::metrics
  PRIVATE meshoptimizer::meshoptimizer OpenMeshCore OpenMeshTools TBB::tbb)
target_include_directories(isokit_bake PRIVATE ${STB_INCLUDE_DIR})

add_library(isokit_extract INTERFACE)
add_library(isokit::extract ALIAS isokit_extract)
target_link_libraries(isokit_extract INTERFACE isokit::core isokit::io isokit::gradient isokit::surface isokit::metrics isokit::export isokit::bake)
