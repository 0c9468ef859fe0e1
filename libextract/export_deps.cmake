# Dependencies of isokit::export (included by libextract/CMakeLists.txt), all Debian 12 packages.
#
# One tinygltf implementation only. Debian ships tinygltf twice: as libtinygltf.so and as a private
# copy inside libdraco.so, which exports ~80 tinygltf:: symbols of its own (see
# `nm -D --defined-only /usr/lib/x86_64-linux-gnu/libdraco.so | c++filt | grep ' tinygltf::'`).
# Linking either shared library next to our own build of the header would give two definitions of
# every tinygltf function, and the dynamic linker would silently let one interpose the other. So:
#  - tinygltf is compiled exactly once, in src/export/tinygltf_implementation.cpp
#    (TINYGLTF_IMPLEMENTATION; configuration macros in include/isokit/export/tinygltf.hpp, the only
#    way any file may include tiny_gltf.h), from the header of libtinygltf-dev; we take
#    only its include directory and never link TinyGLTF::TinyGLTF (libtinygltf.so);
#  - draco is linked statically (draco::draco_static, libdraco.a). A static archive contributes only
#    the members that resolve undefined symbols; the members holding draco's tinygltf copy
#    (tiny_gltf_utils.cc.o, gltf_decoder.cc.o) belong to draco's own glTF transcoder, which we never
#    call, so they are not pulled in and our definitions are the only ones.
# tests/scripts.cmake has a ctest entry (export: one tinygltf) that checks the linked test binary:
# no libdraco.so / libtinygltf.so in its NEEDED entries and exactly one definition of
# tinygltf::TinyGLTF::LoadBinaryFromMemory.
find_package(TinyGLTF REQUIRED)
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
get_target_property(_isokit_tinygltf_inc TinyGLTF::TinyGLTF INTERFACE_INCLUDE_DIRECTORIES)
if(NOT _isokit_tinygltf_inc)
  find_path(_isokit_tinygltf_inc tiny_gltf.h REQUIRED)
endif()
target_include_directories(isokit_export PRIVATE ${_isokit_tinygltf_inc} ${STB_INCLUDE_DIR})
target_link_libraries(isokit_export
  PUBLIC isokit::core
  PRIVATE draco::draco_static meshoptimizer::meshoptimizer OpenMeshCore nlohmann_json::nlohmann_json)
