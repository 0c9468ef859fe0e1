# An isokit client: a separate CMake project built against the installed package.
#   cmake --install build --prefix /opt/isokit
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/isokit && cmake --build build-examples
cmake_minimum_required(VERSION 3.25)
project(isokit_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(isokit 0.1 REQUIRED)
add_executable(goss_to_ply goss_to_ply.cpp)
target_link_libraries(goss_to_ply PRIVATE isokit::extract isokit::samples)
