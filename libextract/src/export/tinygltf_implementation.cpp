// The one translation unit that compiles tinygltf (libextract/export_deps.cmake says why we do not
// link libtinygltf.so, and how libdraco's private copy stays out). The tests use it as a second,
// independent reader of isokit's glTF files, including tinygltf's own Draco decoding.
#define TINYGLTF_IMPLEMENTATION
#include "isokit/export/tinygltf.hpp"
