# Synthetic volumes with analytic gradients, and the path of the small real volumes in data/.
file(GLOB ISOKIT_SAMPLES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(isokit_samples STATIC ${ISOKIT_SAMPLES_SOURCES})
add_library(isokit::samples ALIAS isokit_samples)
target_include_directories(isokit_samples PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(isokit_samples PUBLIC isokit::core PRIVATE TBB::tbb)
target_compile_definitions(isokit_samples PRIVATE ISOKIT_SAMPLES_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
