cmake_minimum_required(VERSION 3.25)
project(isokit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ISOKIT_BUILD_TESTS "Build the Catch2 tests and benchmarks" ON)
option(ISOKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISOKIT_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
option(ISOKIT_PYTHON "Build the isokit Python module (pybind11); on with the tests" ${ISOKIT_BUILD_TESTS})

add_compile_options(-Wall -Wextra)
if(ISOKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Reliability (issue 9): libFuzzer harnesses; sets the fuzzing flags, then adds tests/fuzz/.
if(ISOKIT_FUZZ)
  include(${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/fuzz.cmake)
endif()

# Every dependency is a Debian 12 package (scripts/setup.sh installs them).
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(draco REQUIRED)
find_package(embree 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(nlohmann_json REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)

add_subdirectory(libextract)
add_subdirectory(samples)
add_subdirectory(render)
add_subdirectory(cli)

if(ISOKIT_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()

# After the tests: python/ registers its pytest suite with ctest.
if(ISOKIT_PYTHON)
  add_subdirectory(python)
endif()
