# The Embree 3 preview renderer. It knows meshes and points, never volumes.
file(GLOB ISOKIT_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(isokit_render STATIC ${ISOKIT_RENDER_SOURCES})
add_library(isokit::render ALIAS isokit_render)
target_include_directories(isokit_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(isokit_render PUBLIC isokit::core PRIVATE embree TBB::tbb)
