#pragma once
// A volume: a regular grid of voxels kept in their native type. Index x fastest, then y, then z.
// Index-frame position of voxel (i, j, k) = origin + (i * sx, j * sy, k * sz) (position()); its world
// position is origin + directions * (i * sx, j * sy, k * sz) (world()). The two agree when the file
// declares no orientation (directions = identity).
//
// Stored values may carry a linear map (NIfTI's scl_slope/scl_inter): value = scale * stored + offset.
// It is applied when values are read, never by converting the volume.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "isokit/error.hpp"
#include "isokit/vec.hpp"

namespace isokit {

enum class VoxelType { u8, i8, u16, i16, u32, i32, f32, f64 };

// "u8", "i16", "f32", ... (the names DESIGN.md and the CLI use).
std::string_view type_name(VoxelType t);
// Parses the names above; throws Error naming `what` (an option or field) for anything else.
VoxelType parse_voxel_type(std::string_view name, std::string_view what = "type");
std::size_t type_size(VoxelType t);

template <class T>
struct voxel_type_of;
template <>
struct voxel_type_of<std::uint8_t> {
    static constexpr VoxelType value = VoxelType::u8;
};
template <>
struct voxel_type_of<std::int8_t> {
    static constexpr VoxelType value = VoxelType::i8;
};
template <>
struct voxel_type_of<std::uint16_t> {
    static constexpr VoxelType value = VoxelType::u16;
};
template <>
struct voxel_type_of<std::int16_t> {
    static constexpr VoxelType value = VoxelType::i16;
};
template <>
struct voxel_type_of<std::uint32_t> {
    static constexpr VoxelType value = VoxelType::u32;
};
template <>
struct voxel_type_of<std::int32_t> {
    static constexpr VoxelType value = VoxelType::i32;
};
template <>
struct voxel_type_of<float> {
    static constexpr VoxelType value = VoxelType::f32;
};
template <>
struct voxel_type_of<double> {
    static constexpr VoxelType value = VoxelType::f64;
};

using Dims = std::array<std::size_t, 3>;

struct Volume {
    using Storage = std::variant<std::vector<std::uint8_t>, std::vector<std::int8_t>, std::vector<std::uint16_t>,
                                 std::vector<std::int16_t>, std::vector<std::uint32_t>, std::vector<std::int32_t>,
                                 std::vector<float>, std::vector<double>>;

    Dims dims{0, 0, 0};
    Vec3 spacing{1, 1, 1};
    Vec3 origin{0, 0, 0};
    double scale = 1.0;  // value = scale * stored + offset
    double offset = 0.0;
    // Orientation: column c is the unit world direction of index axis c, as the file declares it
    // (NRRD space directions, NIfTI sform/qform, MetaImage TransformMatrix). Identity otherwise.
    Mat3 directions = identity3();
    // The world frame the file names: "LPS" (NRRD/ITK/DICOM), "RAS" (NIfTI, NRRD RAS and LAS), NRRD's
    // "scanner-xyz", "3D-right-handed", "3D-left-handed"; "" unknown.
    std::string space;
    // Length unit of spacing and origin as the file declares it ("mm", "m", "um"); "" unknown.
    std::string unit;
    Storage voxels;
    // Voxels in memory held by a shared owner instead of `voxels`, or null: a numpy array, a
    // read-only mapping of the volume file, or a reader's buffer (filled once, never zeroed). When
    // set, `voxels` holds an empty vector of the stored type (so type() and visit() still dispatch)
    // and view_of / visit / data() read the external memory, laid out as above (x fastest, no
    // padding). The shared_ptr keeps the memory's owner alive as long as any copy of the volume.
    std::shared_ptr<const void> external;
    std::string source;  // file path or sample spec, for messages and export metadata

    VoxelType type() const { return static_cast<VoxelType>(voxels.index()); }
    std::size_t voxel_count() const { return dims[0] * dims[1] * dims[2]; }
    std::size_t byte_size() const { return voxel_count() * type_size(type()); }
    std::size_t index(std::size_t i, std::size_t j, std::size_t k) const { return i + dims[0] * (j + dims[1] * k); }
    // Value at a voxel in value units (scale and offset applied). For tests and tools, not hot loops.
    double value(std::size_t i, std::size_t j, std::size_t k) const;
    Vec3 position(double i, double j, double k) const {
        return {origin[0] + i * spacing[0], origin[1] + j * spacing[1], origin[2] + k * spacing[2]};
    }
    Vec3 world(double i, double j, double k) const {
        return origin + directions * Vec3{i * spacing[0], j * spacing[1], k * spacing[2]};
    }
    // Raw bytes of the voxel array (native endianness). The mutable form throws Error for a volume
    // over external memory (read-only by contract).
    const void* data() const;
    void* data();
};

// A volume over `count` = nx*ny*nz voxels of type T at `data`, without copying them: `owner` keeps
// the memory alive (it may be a no-op holder when the caller guarantees the lifetime). Checks dims
// (validate_geometry) and that `data` is non-null and aligned for T; throws Error naming `what`.
template <class T>
Volume external_volume(const T* data, Dims dims, std::shared_ptr<const void> owner, std::string_view what = "volume");
// The same for a type known at run time (readers): `data` holds nx*ny*nz voxels of `type`.
Volume external_volume(VoxelType type, const void* data, Dims dims, std::shared_ptr<const void> owner,
                       std::string_view what = "volume");

// Allocates a zero-filled volume. Checks that nx*ny*nz does not overflow and that the bytes fit in
// `max_bytes` (0: the machine's physical memory) before allocating; throws Error naming `what`.
Volume make_volume(Dims dims, VoxelType type, std::string_view what = "volume", std::size_t max_bytes = 0);

// The checks of make_volume without the allocation: returns the voxels' bytes, or throws Error
// naming `what` when nx*ny*nz overflows or the bytes exceed `max_bytes` (0: physical memory).
std::size_t check_voxel_budget(Dims dims, VoxelType type, std::string_view what, std::size_t max_bytes = 0);

// Checks dims and spacing: every dim >= 1, product without overflow, spacing finite and > 0.
// Throws Error prefixed with `what` (usually the file name).
void validate_geometry(const Dims& dims, const Vec3& spacing, std::string_view what);

// Frees v's voxels (its own vector, or its share of the external memory: a mapping, a reader's
// buffer) and keeps the rest, the voxel type included; dims and byte_size() still describe the
// volume, but view_of / visit / data() must not be used after it. For a caller done with the
// voxels that goes on to write or report (extract's write stage holds the mesh, not the volume).
void release_voxels(Volume& v);

// Bytes of physical memory of this machine (sysconf); the default limit for allocations.
std::size_t physical_memory_bytes();

// Min and max of the values (scale and offset applied). Throws Error naming `what` and the first
// non-finite voxel (i, j, k) if a float volume holds NaN or Inf: isokit never extracts from those.
// One parallel pass over the voxels (the finiteness check rides along); the result does not
// depend on the thread count. Front ends call it once after reading and pass the range on.
std::array<double, 2> value_range(const Volume& v, std::string_view what = "volume");

// Throws Error naming the first NaN/Inf voxel; no-op for integer volumes.
void check_finite(const Volume& v, std::string_view what = "volume");

// Typed read-only view: the one place algorithms see the voxel type.
template <class T>
struct VolumeView {
    const T* data = nullptr;
    Dims dims{0, 0, 0};
    std::size_t sy = 0, sz = 0;  // strides of y and z in elements
    double scale = 1.0, offset = 0.0;

    T raw(std::size_t i, std::size_t j, std::size_t k) const { return data[i + sy * j + sz * k]; }
    double value(std::size_t i, std::size_t j, std::size_t k) const {
        return scale * static_cast<double>(raw(i, j, k)) + offset;
    }
};

template <class T>
VolumeView<T> view_of(const Volume& v) {
    const auto& vec = std::get<std::vector<T>>(v.voxels);
    const T* data = v.external ? static_cast<const T*>(v.external.get()) : vec.data();
    return VolumeView<T>{data, v.dims, v.dims[0], v.dims[0] * v.dims[1], v.scale, v.offset};
}

// The one dispatch point from a Volume to typed code: calls f(VolumeView<T>) for the stored type.
template <class F>
decltype(auto) visit(const Volume& v, F&& f) {
    return std::visit(
        [&](const auto& vec) -> decltype(auto) {
            using T = typename std::decay_t<decltype(vec)>::value_type;
            return f(view_of<T>(v));
        },
        v.voxels);
}

}  // namespace isokit
