#include "voxel_data.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <utility>
#include <variant>

#include "byte_swap.hpp"
#include "gzip_inflate.hpp"
#include "input_file.hpp"
#include "isokit/error.hpp"
#include "isokit/uninitialized_buffer.hpp"
#include "text_voxels.hpp"

namespace isokit::io {

std::uint64_t data_bytes(const Dims& dims, VoxelType type, const std::string& context) {
    std::uint64_t bytes = type_size(type);
    for (int a = 0; a < 3; ++a) {
        if (dims[a] != 0 && bytes > std::numeric_limits<std::uint64_t>::max() / dims[a])
            throw Error(context + ": dimensions " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                        std::to_string(dims[2]) + " of " + std::string(type_name(type)) +
                        " overflow 64 bits: no file can hold that many bytes");
        bytes *= dims[a];
    }
    return bytes;
}

namespace {

// Uncompressed voxels read in blocks on all cores, each swapped to native order while it is still
// in cache: one pass over the memory. Blocks are whole elements, so the bytes are the same for any
// thread count.
void read_native(const InputFile& file, std::uint64_t offset, std::size_t bytes, std::size_t element, Endian endian,
                 void* out) {
    constexpr std::size_t kBlock = std::size_t(4) << 20;  // a multiple of every element size
    auto* p = static_cast<unsigned char*>(out);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, (bytes + kBlock - 1) / kBlock, 1), [&](const auto& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b) {
            const std::size_t begin = b * kBlock, n = std::min(bytes, begin + kBlock) - begin;
            file.read_at(p + begin, n, offset + begin, "voxel data");
            to_native(p + begin, n / element, element, endian);
        }
    });
}

}  // namespace

void add_note(const ReadOptions& options, const std::string& note) {
    if (options.notes) options.notes->push_back(note);
}

namespace {

// The volume's description without its voxels, and where they are (ReadOptions::layout).
Volume header_only(const VoxelData& data, const std::string& where, std::uint64_t offset, std::uint64_t rest,
                   std::uint64_t inflated_skip, VoxelLayout& layout) {
    if (data.encoding == Encoding::ascii || data.encoding == Encoding::hex)
        throw Error(where +
                    ": voxels stored as text cannot be read plane by plane; convert the file to raw or gzip "
                    "encoding (isokit reads it whole without --stream/--block)");
    layout = VoxelLayout{};
    layout.file = data.file;
    layout.where = where;
    layout.gzip = data.encoding == Encoding::gzip;
    layout.offset = offset;
    layout.stream_bytes = layout.gzip ? rest : 0;
    layout.inflated_skip = layout.gzip ? inflated_skip : 0;
    layout.endian = data.endian;
    Volume volume;
    // An empty array of the stored type, so that type() and visit() still tell the type.
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        ((std::size_t(data.type) == I ? (void)volume.voxels.emplace<I>() : void()), ...);
    }
    (std::make_index_sequence<std::variant_size_v<Volume::Storage>>{});
    volume.dims = data.dims;
    volume.spacing = data.spacing;
    volume.origin = data.origin;
    volume.directions = data.directions;
    volume.space = data.space;
    volume.unit = data.unit;
    volume.source = data.header;
    return volume;
}

}  // namespace

Volume load_voxels(const VoxelData& data, const ReadOptions& options) {
    validate_geometry(data.dims, data.spacing, data.header);
    const std::uint64_t bytes = data_bytes(data.dims, data.type, data.header);
    const std::string where = data.file == data.header ? data.header : data.header + ": data file '" + data.file + "'";

    InputFile file(data.file, where);
    const std::uint64_t size = file.size();
    std::uint64_t offset = data.offset;
    if (data.encoding == Encoding::raw) {
        if (data.from_end) offset = size >= bytes ? size - bytes : 0;
        const std::uint64_t available = offset <= size ? size - offset : 0;
        if (available < bytes)
            throw Error(where + ": data is short: " + std::to_string(bytes) + " bytes of voxels (" +
                        std::to_string(data.dims[0]) + " x " + std::to_string(data.dims[1]) + " x " +
                        std::to_string(data.dims[2]) + " " + std::string(type_name(data.type)) + ") from byte " +
                        std::to_string(offset) + " need a file of " + std::to_string(offset + bytes) +
                        " bytes, it holds " + std::to_string(size) + " (" + std::to_string(bytes - available) +
                        " missing)");
        if (data.exact && available > bytes)
            throw Error(where + ": file holds " + std::to_string(available - bytes) + " bytes more than the " +
                        std::to_string(offset) + " header bytes + " + std::to_string(bytes) +
                        " bytes of voxels; check the dimensions, type and header bytes");
    } else if (data.encoding == Encoding::ascii || data.encoding == Encoding::hex) {
        // Before allocating: text needs at least 2 bytes a value (a digit and a separator), hex 2
        // digits a byte.
        const std::uint64_t available = offset <= size ? size - offset : 0;
        const std::uint64_t count = bytes / type_size(data.type);
        const bool ascii = data.encoding == Encoding::ascii;
        const std::uint64_t needed = ascii ? (count > 0 ? 2 * count - 1 : 0) : 2 * bytes;
        if (available < needed)
            throw Error(where + ": data is short: " + std::to_string(count) + " voxels as " +
                        (ascii ? "text need at least " : "hex need ") + std::to_string(needed) + " bytes from byte " +
                        std::to_string(offset) + ", the file holds " + std::to_string(available));
    } else {
        if (offset >= size)
            throw Error(where + ": data is short: the gzip data should start at byte " + std::to_string(offset) +
                        " but the file holds only " + std::to_string(size) + " bytes");
        if (data.inflated_skip > std::numeric_limits<std::uint64_t>::max() - bytes)
            throw Error(where + ": byte skip " + std::to_string(data.inflated_skip) + " is too large");
        check_inflatable(where, size - offset, data.inflated_skip + bytes, "data is short");
    }
    std::uint64_t inflated_skip = data.inflated_skip;
    if (data.encoding == Encoding::gzip && data.from_end) {
        // The start of data at the end of a stream is known only once the stream is measured.
        GzipReader measure(file, offset, size - offset);
        const std::uint64_t total = measure.skip_to_end();
        if (total < bytes)
            throw Error(where + ": data is short: the gzip data inflates to " + std::to_string(total) + " bytes, " +
                        std::to_string(bytes) + " bytes of voxels are promised at its end");
        inflated_skip = total - bytes;
    }

    // Streaming reads planes itself: only the layout, no voxels (and no budget: that is the point).
    if (options.layout) return header_only(data, where, offset, size - offset, inflated_skip, *options.layout);

    check_voxel_budget(data.dims, data.type, data.header, options.max_bytes);
    const std::size_t element = type_size(data.type);
    std::shared_ptr<const void> voxels;
    if (options.map && data.encoding == Encoding::raw && data.endian == native_endian() && offset % element == 0)
        voxels = file.map(offset, bytes);
    if (!voxels) {
        const std::shared_ptr<void> buffer = uninitialized_buffer(bytes);
        void* out = buffer.get();
        const std::size_t count = bytes / element;
        if (data.encoding == Encoding::raw) {
            read_native(file, offset, bytes, element, data.endian, out);
        } else if (data.encoding == Encoding::ascii) {
            // Parsed into native values: no byte order to fix.
            read_ascii_voxels(file, offset, data.type, count, out, where);
        } else if (data.encoding == Encoding::hex) {
            read_hex_bytes(file, offset, bytes, out, where);
            parallel_to_native(out, count, element, data.endian);
        } else {
            GzipReader gz(file, offset, size - offset);
            gz.skip(inflated_skip, "bytes before the voxels");
            gz.read_exact(out, bytes, "voxel data");
            if (data.gzip_must_end && !gz.at_end())
                throw Error(where + ": gzip data holds more than the " + std::to_string(inflated_skip + bytes) +
                            " bytes the header promises; the sizes or type are wrong");
            parallel_to_native(out, count, element, data.endian);
        }
        voxels = buffer;
    }
    Volume volume = external_volume(data.type, voxels.get(), data.dims, voxels, data.header);
    volume.spacing = data.spacing;
    volume.origin = data.origin;
    volume.directions = data.directions;
    volume.space = data.space;
    volume.unit = data.unit;
    return volume;
}

}  // namespace isokit::io
