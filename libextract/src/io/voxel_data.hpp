#pragma once
// Where a header says the voxels are, and the one routine that loads them: every reader describes
// its data with a VoxelData and calls load_voxels, which checks the description against the file
// (sizes, overflow, short data, compressed size) before it allocates the volume.
#include <cstdint>
#include <limits>
#include <string>

#include "isokit/io/read_volume.hpp"
#include "isokit/volume.hpp"

namespace isokit::io {

// raw: the bytes as they are; gzip: a gzip or zlib stream; ascii: numbers as text; hex: two hex
// digits per byte (NRRD's text encodings).
enum class Encoding { raw, gzip, ascii, hex };

struct VoxelData {
    std::string header;        // the file the user named (messages, Volume::source)
    std::string file;          // the file holding the voxels (the header itself when attached)
    std::uint64_t offset = 0;  // byte of `file` where the voxels (or the gzip stream) start
    bool from_end = false;     // the voxels are the last bytes of the file (raw) or of the inflated
                               // stream (gzip; inflated_skip unused)
    bool exact = false;        // raw only: refuse bytes after the voxels (headerless formats)
    Encoding encoding = Encoding::raw;
    std::uint64_t inflated_skip = 0;  // gzip: inflated bytes before the voxels
    bool gzip_must_end = true;        // gzip: refuse a stream holding more than skip + voxels
    Endian endian = Endian::little;
    VoxelType type = VoxelType::u8;
    Dims dims{0, 0, 0};
    Vec3 spacing{1, 1, 1};
    Vec3 origin{0, 0, 0};
    Mat3 directions = identity3();  // Volume::directions, space and unit
    std::string space;
    std::string unit;
};

// Bytes of dims[0] * dims[1] * dims[2] voxels of `type`; Error naming `context` on overflow.
std::uint64_t data_bytes(const Dims& dims, VoxelType type, const std::string& context);

// Validates the geometry, checks the data against the file, allocates and reads the voxels in
// native byte order. Volume::source is `data.header`.
Volume load_voxels(const VoxelData& data, const ReadOptions& options);

// Appends a note for the caller (see ReadOptions::notes).
void add_note(const ReadOptions& options, const std::string& note);

}  // namespace isokit::io
