#pragma once
// Voxels written as text, as NRRD's "ascii" and "hex" encodings store them. Both stream through
// the file in blocks, so a large text file costs no second copy in memory.
#include <cstddef>
#include <cstdint>
#include <string>

#include "input_file.hpp"
#include "isokit/volume.hpp"

namespace isokit::io {

// Reads `count` numbers of `type` from byte `offset` of `file` into `out` (native type, count
// elements), separated by white space or commas. Integers must be whole and within the type's
// range; floating-point values may be written in any form std::from_chars accepts. Text after
// the last number is ignored. Throws Error starting with `where` for a bad or missing number.
void read_ascii_voxels(InputFile& file, std::uint64_t offset, VoxelType type, std::size_t count, void* out,
                       const std::string& where);

// Reads `bytes` bytes written as pairs of hex digits (either case; white space between pairs
// ignored) from byte `offset` of `file`. Throws Error starting with `where` for another
// character or too few digits.
void read_hex_bytes(InputFile& file, std::uint64_t offset, std::size_t bytes, void* out, const std::string& where);

}  // namespace isokit::io
