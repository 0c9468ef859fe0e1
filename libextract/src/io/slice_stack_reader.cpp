// Slice stacks: one headerless raw file per z-slice (the Stanford/UNC archive style, MRbrain.1 ..
// MRbrain.109). Every slice file is checked before the volume is allocated.
#include <cstdint>
#include <vector>

#include "byte_swap.hpp"
#include "input_file.hpp"
#include "isokit/error.hpp"
#include "isokit/io/read_volume.hpp"
#include "isokit/uninitialized_buffer.hpp"
#include "slice_pattern.hpp"
#include "voxel_data.hpp"

namespace isokit {

Volume read_slice_stack(const std::string& pattern, int first, int last, const RawOptions& raw,
                        const ReadOptions& options) {
    const io::SlicePattern parsed = io::parse_slice_pattern(pattern);
    const std::string what = "slice stack '" + pattern + "'";
    if (options.layout) throw Error(what + ": slice stacks are read whole; plane streaming needs one volume file");
    if (first < 0 || last < first)
        throw Error(what + ": slice range " + std::to_string(first) + ".." + std::to_string(last) +
                    " is empty or negative (need 0 <= first <= last)");
    const Dims dims{raw.dims[0], raw.dims[1], static_cast<std::size_t>(last - first) + 1};
    validate_geometry(dims, raw.spacing, what);
    const std::uint64_t slice_bytes = io::data_bytes({dims[0], dims[1], 1}, raw.type, what);
    const std::uint64_t expected = raw.header_bytes + slice_bytes;

    auto slice_label = [&](int number) {
        return "slice " + std::to_string(number) + " of " + std::to_string(first) + ".." + std::to_string(last);
    };
    std::vector<std::string> names;
    for (int number = first; number <= last; ++number) {
        const std::string name = io::slice_file_name(parsed, number);
        std::uint64_t size = 0;
        try {
            size = io::InputFile(name).size();
        } catch (const Error& e) {
            throw Error(std::string(e.what()) + " (" + slice_label(number) + " of " + what + "; slice missing)");
        }
        if (size != expected)
            throw Error(name + ": " + slice_label(number) + " holds " + std::to_string(size) + " bytes, expected " +
                        std::to_string(raw.header_bytes) + " header + " + std::to_string(slice_bytes) +
                        " data = " + std::to_string(expected) + " (" +
                        (size < expected ? "slice short, " + std::to_string(expected - size) + " missing"
                                         : std::to_string(size - expected) + " extra") +
                        ")");
        names.push_back(name);
    }

    const std::size_t bytes = check_voxel_budget(dims, raw.type, what, options.max_bytes);
    const std::shared_ptr<void> buffer = uninitialized_buffer(bytes);
    auto* out = static_cast<unsigned char*>(buffer.get());
    for (std::size_t k = 0; k < names.size(); ++k) {
        io::InputFile slice(names[k]);
        slice.read_at(out + k * slice_bytes, slice_bytes, raw.header_bytes, "slice");
    }
    io::parallel_to_native(out, bytes / type_size(raw.type), type_size(raw.type), raw.endian);
    Volume volume = external_volume(raw.type, out, dims, buffer, pattern);
    volume.spacing = raw.spacing;
    volume.origin = raw.origin;
    return volume;
}

}  // namespace isokit
