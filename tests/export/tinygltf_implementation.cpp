// The one translation unit that compiles tinygltf, for the tests only: they use it as a second,
// independent reader of isokit's glTF files, including tinygltf's own Draco decoding. The product
// reads and writes glTF through nlohmann::json and never links tinygltf (tests/CMakeLists.txt says
// why libtinygltf.so is not linked either).
#define TINYGLTF_IMPLEMENTATION
#include "tinygltf.hpp"
