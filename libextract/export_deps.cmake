# Dependencies of isokit::export (included by libextract/CMakeLists.txt), all Debian 12 packages.
#
# The glTF reader and writer work on nlohmann::json; tinygltf is not part of the product (the tests
# compile it as an independent second reader, tests/CMakeLists.txt). draco is linked statically
# (draco::draco_static, libdraco.a): libdraco.so exports a private copy of tinygltf (~80
# tinygltf:: symbols) that would clash with the tests' copy, while a static archive contributes only
# the members that resolve undefined symbols, and the members holding that copy
# (tiny_gltf_utils.cc.o, gltf_decoder.cc.o) belong to draco's own glTF transcoder, which we never
# call.
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
find_package(nlohmann_json REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
target_include_directories(isokit_export PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(isokit_export
  PUBLIC isokit::core
  PRIVATE draco::draco_static meshoptimizer::meshoptimizer nlohmann_json::nlohmann_json)
add_dependencies(isokit_export isokit_openmesh)  # OBJ/OFF: what links export can write them
