#pragma once
// NRRD's type spellings (the NRRD0005 format definition lists several per type).
#include <string>
#include <string_view>

#include "isokit/volume.hpp"

namespace isokit::io {

// Any NRRD spelling of the 8 voxel types ("uchar", "unsigned char", "uint8", "uint8_t", ...).
// 64-bit integers and "block" are refused with a message saying so; throws Error naming `context`.
VoxelType parse_nrrd_type(std::string_view spelling, const std::string& context);
// The spelling isokit writes: "uint8", "int16", "float", ...
std::string_view nrrd_type_name(VoxelType type);

}  // namespace isokit::io
