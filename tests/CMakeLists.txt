# One Catch2 executable per module (sources in tests/<module>/), so each builds and runs alone.
add_library(isokit_catch_main OBJECT catch_main.cpp)
target_link_libraries(isokit_catch_main PUBLIC Catch2::Catch2)
include(Catch)

set(ISOKIT_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

function(isokit_test name)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(test_${name} ${_src} $<TARGET_OBJECTS:isokit_catch_main>)
  target_link_libraries(test_${name} PRIVATE Catch2::Catch2 ${ARGN})
  target_compile_definitions(test_${name} PRIVATE
    ISOKIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ISOKIT_BINARY_DIR="${PROJECT_BINARY_DIR}"
    ISOKIT_CLI="$<TARGET_FILE:isokit>")
  catch_discover_tests(test_${name} TEST_PREFIX "${name}: " PROPERTIES TIMEOUT 600)
endfunction()

isokit_test(io isokit::io isokit::samples)
isokit_test(samples isokit::samples isokit::gradient)
isokit_test(gradient isokit::gradient isokit::samples isokit::surface isokit::metrics)
isokit_test(surface isokit::surface isokit::samples isokit::export)
isokit_test(export isokit::export isokit::samples isokit::surface)
isokit_test(render isokit::render isokit::export isokit::samples isokit::surface)
isokit_test(bake isokit::bake isokit::samples isokit::surface isokit::export)
isokit_test(cli isokit::core)
if(TARGET test_cli)
  add_dependencies(test_cli isokit)
endif()

# Scripted tests (validators, browsers, CLI end to end) live in tests/scripts.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/scripts.cmake OPTIONAL)
# Google Benchmark programs (not run by ctest).
include(${CMAKE_CURRENT_SOURCE_DIR}/bench/bench.cmake OPTIONAL)
