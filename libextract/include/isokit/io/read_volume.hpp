#pragma once
// Volume readers. Every reader checks each header field against the file before allocating:
// dims whose product overflows or exceeds the memory limit, data shorter than promised, unknown
// types, bad gzip, non-finite or non-positive spacing all throw Error naming the file and field.
#include <cstddef>
#include <optional>
#include <string>

#include "isokit/volume.hpp"

namespace isokit {

enum class Endian { little, big };

// What the user says about a headerless raw file (or a slice stack).
struct RawOptions {
    Dims dims{0, 0, 0};
    VoxelType type = VoxelType::u8;
    Endian endian = Endian::little;
    Vec3 spacing{1, 1, 1};
    Vec3 origin{0, 0, 0};
    std::size_t header_bytes = 0;  // skipped at the start of the file (of each slice for stacks)
};

struct ReadOptions {
    std::size_t max_bytes = 0;  // refuse volumes larger than this (0: physical memory)
};

// NRRD (.nrrd, .nhdr; attached or detached data; raw or gzip; any endianness).
Volume read_nrrd(const std::string& path, const ReadOptions& options = {});
// MetaImage (.mha, .mhd).
Volume read_metaimage(const std::string& path, const ReadOptions& options = {});
// NIfTI-1 (.nii, .nii.gz). scl_slope/scl_inter become Volume::scale/offset.
Volume read_nifti(const std::string& path, const ReadOptions& options = {});
// Headerless raw file described by `raw`.
Volume read_raw(const std::string& path, const RawOptions& raw, const ReadOptions& options = {});
// One raw file per z-slice: `pattern` is printf-style with one integer conversion (e.g.
// "MRbrain.%d"), slices first..last inclusive; raw.dims[2] is ignored (last - first + 1 slices).
Volume read_slice_stack(const std::string& pattern, int first, int last, const RawOptions& raw,
                        const ReadOptions& options = {});

// Chooses the reader by extension (.nrrd/.nhdr, .mha/.mhd, .nii/.nii.gz); `raw` given means a raw file.
Volume read_volume(const std::string& path, const std::optional<RawOptions>& raw = std::nullopt,
                   const ReadOptions& options = {});

// Writes an attached-header NRRD (raw encoding, or gzip when `gzip`), atomically (temp + rename).
void write_nrrd(const Volume& volume, const std::string& path, bool gzip = false);

}  // namespace isokit
