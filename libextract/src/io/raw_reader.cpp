// Headerless raw files: everything about the voxels comes from the user, so the file size is the
// only check available and it must match exactly.
#include "isokit/io/read_volume.hpp"
#include "voxel_data.hpp"

namespace isokit {

Volume read_raw(const std::string& path, const RawOptions& raw, const ReadOptions& options) {
    io::VoxelData data;
    data.header = path;
    data.file = path;
    data.offset = raw.header_bytes;
    data.exact = true;
    data.endian = raw.endian;
    data.type = raw.type;
    data.dims = raw.dims;
    data.spacing = raw.spacing;
    data.origin = raw.origin;
    return io::load_voxels(data, options);
}

}  // namespace isokit
