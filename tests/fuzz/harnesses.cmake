# One libFuzzer executable per harness (fuzz_<name>.cpp), sharing harness_support.cpp. Only
# configured with ISOKIT_FUZZ=ON: fuzz.cmake includes this file once the whole tree is configured.
# Seeds in corpus/<name>/, runner run_fuzzers.sh. A new harness joins the list below.
find_package(ZLIB REQUIRED)
add_library(isokit_fuzz_support STATIC ${CMAKE_CURRENT_LIST_DIR}/harness_support.cpp)
target_link_libraries(isokit_fuzz_support PUBLIC isokit::core PRIVATE ZLIB::ZLIB)

add_custom_target(isokit_fuzzers)
foreach(_name IN ITEMS fuzz_filter_name fuzz_gltf fuzz_metaimage fuzz_nifti fuzz_nrrd fuzz_ply fuzz_raw
                       fuzz_slice_stack fuzz_volume_spec)
  add_executable(${_name} ${CMAKE_CURRENT_LIST_DIR}/${_name}.cpp)
  set_target_properties(${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer)
  # Each harness links only the module it fuzzes, so one can be built while others are in progress.
  if(_name MATCHES "^fuzz_(ply|gltf)$")
    set(_module isokit::export)
  elseif(_name STREQUAL "fuzz_filter_name")
    set(_module isokit::gradient)
  elseif(_name STREQUAL "fuzz_volume_spec")
    set(_module isokit::samples)
  else()
    set(_module isokit::io)
  endif()
  target_link_libraries(${_name} PRIVATE isokit_fuzz_support ${_module})
  add_dependencies(isokit_fuzzers ${_name})
endforeach()
