#pragma once
// tinygltf with isokit's configuration. Include tiny_gltf.h only through this header: its inline
// code depends on these macros (TinyGLTF's default image loader, for one), and every translation
// unit must see the same definitions as the single compiled implementation
// (tinygltf_implementation.cpp beside this file). isokit's files hold no images, so stb is left out;
// TINYGLTF_ENABLE_DRACO makes tinygltf decode KHR_draco_mesh_compression itself.
#define TINYGLTF_ENABLE_DRACO
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>
