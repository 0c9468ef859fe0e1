#pragma once
// Volume readers and the NRRD writer. Every reader checks each header field against the file before
// allocating: dims whose product overflows or exceeds the memory limit, data shorter than promised,
// unknown types, bad gzip, non-finite or non-positive spacing all throw Error naming the file and
// field. Voxels keep their stored type, byte-swapped to native order; float volumes may hold NaN or
// Inf (callers run check_finite before extracting).
//
// Policies shared by the readers:
// - Orientation: Volume has no direction matrix. A file whose axes are rotated, flipped or permuted
//   relative to its world frame (NRRD `space directions`, MetaImage `TransformMatrix`, NIfTI sform)
//   is read on its own index grid: spacing = the length of each axis' direction vector, origin =
//   the world position of voxel (0, 0, 0); the orientation is dropped and a note says so (see
//   ReadOptions::notes). Sheared (non-orthogonal) NRRD directions are refused.
// - Trailing bytes: headered formats (NRRD raw, MetaImage raw, NIfTI) ignore bytes after the data
//   they describe; headerless raw files and slice files must hold exactly header + data bytes,
//   since a wrong size there almost always means wrong dims or type. A gzip stream (NRRD,
//   MetaImage) must inflate to exactly what the header promises; it is never inflated further.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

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
    // When set, readers append one line per thing the user should know but that is not an error
    // (orientation dropped, a header field ignored). Each note starts with the file name.
    std::vector<std::string>* notes = nullptr;
};

// NRRD (.nrrd, .nhdr; NRRD0001..NRRD0005): attached or detached data (`data file:` / `datafile:`,
// relative to the header's folder, or LIST / format-string forms are refused), raw, gzip, ascii
// (numbers separated by white space or commas) or hex encoding (bzip2 is refused), little or big
// endian, `byte skip` (-1 for raw: data at the end) and `line skip` (not with gzip),
// `dimension` 3 (2 reads as nz = 1), `sizes`, `spacings` or `space directions`, `space origin`
// (or `axis mins` without a space). Fields NRRD defines but isokit does not need (kinds, units,
// labels, ...) are accepted; an unknown field is an error. Key/value pairs `isokit_value_scale:=`
// and `isokit_value_offset:=` (written by write_nrrd) set Volume::scale/offset.
Volume read_nrrd(const std::string& path, const ReadOptions& options = {});
// MetaImage (.mha, .mhd): NDims 2 or 3, DimSize, ElementType (MET_UCHAR ... MET_DOUBLE; MET_LONG and
// MET_ULONG are 32-bit as in MetaIO), ElementSpacing (ElementSize when absent), Offset / Position /
// Origin, ElementDataFile LOCAL or a file relative to the header, BinaryDataByteOrderMSB /
// ElementByteOrderMSB, CompressedData (zlib or gzip stream), HeaderSize (bytes skipped before the
// data, after the header for LOCAL; -1: the data are the last bytes of the file).
// Unknown keys are ignored, as MetaIO does (ITK writes its metadata dictionary as extra keys).
Volume read_metaimage(const std::string& path, const ReadOptions& options = {});
// NIfTI-1 (.nii, .nii.gz; compression detected from the gzip magic), either byte order (from
// sizeof_hdr), and .hdr/.img pairs (magic "ni1"; `path` names either file, the other has the same
// name; either may be gzipped as .hdr.gz/.img.gz). scl_slope/scl_inter become Volume::scale/offset (slope 0 or non-finite: none).
// Spacing = pixdim[1..3]; origin = the sform translation when sform_code > 0, else qoffset when
// qform_code > 0, else 0. 4-D files with more than one volume are refused.
Volume read_nifti(const std::string& path, const ReadOptions& options = {});
// Headerless raw file described by `raw`; the file must hold exactly header_bytes + data bytes.
Volume read_raw(const std::string& path, const RawOptions& raw, const ReadOptions& options = {});
// One raw file per z-slice: `pattern` is printf-style with exactly one integer conversion
// (%d, %i, %u with optional flags 0-+ and space, width and precision, e.g. "MRbrain.%d",
// "slice%03d.raw"; "%%" is a literal %), slices first..last inclusive; raw.dims[2] is ignored
// (last - first + 1 slices). Each slice file must hold exactly header_bytes + nx*ny voxels.
// Volume::source is the pattern.
Volume read_slice_stack(const std::string& pattern, int first, int last, const RawOptions& raw,
                        const ReadOptions& options = {});

// Chooses the reader by extension (.nrrd/.nhdr, .mha/.mhd, .nii/.nii.gz, any case); `raw` given
// means a raw file. Other extensions are recognised by their content (NRRD magic, NIfTI-1
// sizeof_hdr, MetaImage keys), else Error.
Volume read_volume(const std::string& path, const std::optional<RawOptions>& raw = std::nullopt,
                   const ReadOptions& options = {});

// Writes an attached-header NRRD0004 (raw encoding, or gzip when `gzip`), atomically (temp +
// rename): type, dimension 3, sizes, `space: left-posterior-superior`, diagonal `space directions`
// from the spacing, `space origin`, little endian. scale/offset other than 1/0 are kept as
// key/value pairs. read_nrrd gives back every voxel byte-exact.
void write_nrrd(const Volume& volume, const std::string& path, bool gzip = false);

}  // namespace isokit
