# libFuzzer configuration (ISOKIT_FUZZ=ON), included by the top-level CMakeLists.txt before the
# libraries are added. Every library is compiled with coverage instrumentation and ASan + UBSan
# (-fsanitize=fuzzer-no-link,address,undefined) so that the fuzzers see inside the readers; only the
# harnesses link libFuzzer's main (-fsanitize=fuzzer). The harnesses themselves are added once the
# whole tree is configured (deferred), because they link isokit::io, isokit::export, ...
# Run them with tests/fuzz/run_fuzzers.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ISOKIT_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g)
add_link_options(-fsanitize=address,undefined)
# A deferred call may not add subdirectories, so the harnesses are an included file; EVAL bakes
# its path in now (a deferred call expands its arguments only when it runs).
cmake_language(EVAL CODE
  "cmake_language(DEFER DIRECTORY [[${CMAKE_SOURCE_DIR}]] CALL include [[${CMAKE_CURRENT_LIST_DIR}/harnesses.cmake]])")
