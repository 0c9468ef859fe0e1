cmake_minimum_required(VERSION 3.25)
project(isokit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ISOKIT_BUILD_TESTS "Build the Catch2 and scripted tests (ctest)" ON)
option(ISOKIT_BUILD_BENCHMARKS "Configure the benchmark programs (needs Google Benchmark)" OFF)
option(ISOKIT_WERROR "Treat compiler warnings as errors (CI builds with it)" OFF)
option(ISOKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISOKIT_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
option(ISOKIT_MPI "Build the MPI driver (extract --mpi, OpenMPI); scripts/test.sh turns it on" OFF)
option(ISOKIT_PYTHON "Build the isokit Python module (pybind11); on with the tests" ${ISOKIT_BUILD_TESTS})

add_compile_options(-Wall -Wextra -Wshadow)
if(ISOKIT_WERROR)
  add_compile_options(-Werror)
endif()
# GCC 12's -Wrestrict fires on libstdc++'s own inlined std::string concatenation at -O2 (GCC bug
# 105329): thousands of false reports in code that only adds strings. Off for GCC 12 only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(ISOKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Reliability (issue 9): libFuzzer harnesses; sets the fuzzing flags, then adds tests/fuzz/.
if(ISOKIT_FUZZ)
  include(${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/fuzz.cmake)
endif()

# Every dependency is a Debian 12 package (scripts/setup.sh installs them), found by the module
# that uses it.
include(GNUInstallDirs)
# isokit's plug-ins (the OpenMesh one, libextract/src/openmesh/openmesh_plugin.hpp) live in
# LIBDIR/isokit; the loader looks there relative to the program or Python module that loads them
# (bin/ and LIBDIR/isokit installed, build/<folder>/ and build/LIBDIR/isokit while built), then at
# the absolute install path, so that a tree installed with another --prefix still finds them. No run path: an empty entry in one would search the working directory.
set(ISOKIT_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/isokit)
set(ISOKIT_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_FULL_LIBDIR}/isokit)
file(RELATIVE_PATH ISOKIT_PLUGIN_RELATIVE_DIR ${CMAKE_INSTALL_FULL_BINDIR} ${ISOKIT_PLUGIN_INSTALL_DIR})
# ... and relative to the Python module's lib/pythonX.Y/dist-packages (python/CMakeLists.txt).
file(RELATIVE_PATH ISOKIT_PLUGIN_FROM_PYTHON_DIR ${CMAKE_INSTALL_PREFIX}/lib/python/dist-packages
  ${ISOKIT_PLUGIN_INSTALL_DIR})
add_subdirectory(libextract)
add_subdirectory(samples)
add_subdirectory(render)
add_subdirectory(cli)

# cmake --install: the program, headers, static libraries and the package (find_package(isokit)).
include(CMakePackageConfigHelpers)
set(ISOKIT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/isokit)
install(EXPORT isokitTargets NAMESPACE isokit:: DESTINATION ${ISOKIT_CMAKE_DIR})
configure_package_config_file(cmake/isokitConfig.cmake.in ${PROJECT_BINARY_DIR}/isokitConfig.cmake
  INSTALL_DESTINATION ${ISOKIT_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/isokitConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/isokitConfig.cmake ${PROJECT_BINARY_DIR}/isokitConfigVersion.cmake
  DESTINATION ${ISOKIT_CMAKE_DIR})

if(ISOKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ISOKIT_BUILD_BENCHMARKS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/tests/bench/bench.cmake)
endif()

# After the tests: python/ registers its pytest suite with ctest.
if(ISOKIT_PYTHON)
  add_subdirectory(python)
endif()
