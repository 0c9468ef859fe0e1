# The isokit command: wires the pieces, holds no algorithm.
file(GLOB ISOKIT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(isokit ${ISOKIT_CLI_SOURCES})
target_link_libraries(isokit PRIVATE isokit::extract isokit::samples isokit::render CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)
target_compile_definitions(isokit PRIVATE ISOKIT_VERSION="${PROJECT_VERSION}")
