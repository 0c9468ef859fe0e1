#pragma once
// Volume readers and the NRRD writer. Every reader checks each header field against the file before
// allocating: dims whose product overflows or exceeds the memory limit, data shorter than promised,
// unknown types, bad gzip, non-finite or non-positive spacing all throw Error naming the file and
// field. Voxels keep their stored type, byte-swapped to native order; float volumes may hold NaN or
// Inf (callers run value_range or check_finite before extracting). Voxel memory is never zeroed:
// uncompressed native-order data are a read-only mapping of the file (ReadOptions::map), the rest
// is read into uninitialised memory, byte-swapped in parallel block by block as it arrives.
//
// Policies shared by the readers:
// - Orientation: readers fill Volume::directions (unit direction of each index axis in the file's
//   world), spacing (the length of each axis' step) and origin (the world position of voxel
//   (0, 0, 0)), plus Volume::space and, where the file says it, Volume::unit. Rotated, flipped,
//   permuted and sheared (non-orthogonal) grids are all kept; only axes so close to one plane that
//   the grid has no usable inverse (|det| < 1e-3) are refused. A zero (or absent) spacing on an
//   axis of size 1 reads as 1, as pynrrd, nibabel, ITK and teem do.
// - Trailing bytes: headered formats (NRRD raw, MetaImage raw, NIfTI) ignore bytes after the data
//   they describe; headerless raw files and slice files must hold exactly header + data bytes,
//   since a wrong size there almost always means wrong dims or type. A gzip stream (NRRD,
//   MetaImage) must inflate to exactly what the header promises; it is never inflated further.
#include <cstddef>
#include <cstdint>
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

// Where a file keeps its voxels, for readers that stream them plane by plane
// (isokit/stream/plane_source.hpp): raw bytes at an offset, or inside a gzip/zlib stream.
struct VoxelLayout {
    std::string file;   // the file holding the voxels
    std::string where;  // how messages name it ("scan.nhdr: data file 'scan.raw'")
    bool gzip = false;
    std::uint64_t offset = 0;         // raw: the first voxel byte; gzip: the stream's first byte
    std::uint64_t stream_bytes = 0;   // gzip: compressed bytes from offset
    std::uint64_t inflated_skip = 0;  // gzip: inflated bytes before the voxels
    Endian endian = Endian::little;
};

struct ReadOptions {
    std::size_t max_bytes = 0;  // refuse volumes larger than this (0: physical memory)
    // When set, the reader checks the header against the file as always but loads no voxels: it
    // fills *layout and returns the volume's geometry, type and value map with an empty voxel array
    // (voxel_count() still counts the file's voxels; max_bytes does not apply). Text encodings
    // (NRRD ascii, hex) and slice stacks have no layout: Error.
    VoxelLayout* layout = nullptr;
    // When set, readers append one line per thing the user should know but that is not an error
    // (orientation dropped, a header field ignored). Each note starts with the file name.
    std::vector<std::string>* notes = nullptr;
    // Uncompressed voxels in native byte order, aligned for their type in the file, are mapped
    // read-only instead of copied (Volume::external holds the mapping), on local filesystems;
    // false reads them into memory, for files another program may truncate during the run.
    bool map = true;
};

// NRRD (.nrrd, .nhdr; NRRD0001..NRRD0005): attached or detached data (`data file:` / `datafile:`,
// relative to the header's folder, or LIST / format-string forms are refused), raw, gzip, ascii
// (numbers separated by white space or commas) or hex encoding (bzip2 is refused), little or big
// endian, `byte skip` (inflated bytes for gzip; -1 for raw or gzip: data at the end of the file or
// of the inflated stream) and `line skip` (lines of the file, before any compressed stream, as
// teem counts them), `dimension` 3 (2 reads as nz = 1), `sizes`, `spacings` or `space directions`,
// `space origin`, `space units`, or `axis mins` (and `axis maxs`) without a space, honouring
// `centers` (cell, teem's default, puts the first sample half a step past the min). Spaces: RAS,
// LPS, scanner-xyz, 3D-right-handed and 3D-left-handed keep the file's coordinates (Volume::space
// "RAS", "LPS", ...); LAS is read as RAS with x mirrored. Fields NRRD defines but isokit does not
// need (kinds, labels, ...) are accepted; an unknown field is an error. Key/value pairs
// `isokit_value_scale:=` and `isokit_value_offset:=` (written by write_nrrd) set Volume::scale/offset.
Volume read_nrrd(const std::string& path, const ReadOptions& options = {});
// MetaImage (.mha, .mhd): NDims 2 or 3, DimSize, ElementType (MET_UCHAR ... MET_DOUBLE; MET_LONG and
// MET_ULONG are 32-bit as in MetaIO), ElementSpacing (ElementSize when absent), Offset / Position /
// Origin (world position of voxel (0, 0, 0)), TransformMatrix (Rotation, Orientation) as ITK reads
// it: row a of the written matrix is the direction of index axis a, in ITK's LPS world
// (Volume::space "LPS"); CenterOfRotation and AnatomicalOrientation are ignored for images, as ITK
// does. ElementDataFile LOCAL or a file relative to the header, BinaryDataByteOrderMSB /
// ElementByteOrderMSB, CompressedData (zlib or gzip stream), HeaderSize (bytes skipped before the
// data, after the header for LOCAL; -1: the data are the last bytes of the file).
// Unknown keys are ignored, as MetaIO does (ITK writes its metadata dictionary as extra keys).
Volume read_metaimage(const std::string& path, const ReadOptions& options = {});
// NIfTI-1 (.nii, .nii.gz; compression detected from the gzip magic), either byte order (from
// sizeof_hdr), and .hdr/.img pairs (magic "ni1"; `path` names either file, the other has the same
// name; either may be gzipped as .hdr.gz/.img.gz). scl_slope/scl_inter become Volume::scale/offset (slope 0 or
// non-finite: none). Geometry as the standard orders it: the sform when sform_code > 0, else the qform when qform_code
// > 0 (quaternion, qfac = sign of pixdim[0], pixdim, qoffset), both RAS (Volume::space "RAS"), else pixdim alone
// (method 1: identity directions, origin 0, no space). xyzt_units gives Volume::unit (m, mm, um). 4-D files with more
// than one volume are refused.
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
// rename): type, dimension 3, sizes, `space` (the volume's own, left-posterior-superior when it
// names none), `space directions` (directions times spacing), `space origin`, `space units` when
// the unit is known, little endian. scale/offset other than 1/0 are kept as key/value pairs.
// read_nrrd gives back every voxel byte-exact, the geometry to rounding (exactly when axis-aligned).
void write_nrrd(const Volume& volume, const std::string& path, bool gzip = false);

}  // namespace isokit
