#include "isokit/volume.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace isokit {

std::string_view type_name(VoxelType t) {
    switch (t) {
        case VoxelType::u8:
            return "u8";
        case VoxelType::i8:
            return "i8";
        case VoxelType::u16:
            return "u16";
        case VoxelType::i16:
            return "i16";
        case VoxelType::u32:
            return "u32";
        case VoxelType::i32:
            return "i32";
        case VoxelType::f32:
            return "f32";
        case VoxelType::f64:
            return "f64";
    }
    return "?";
}

VoxelType parse_voxel_type(std::string_view name, std::string_view what) {
    for (int t = 0; t <= static_cast<int>(VoxelType::f64); ++t)
        if (type_name(static_cast<VoxelType>(t)) == name) return static_cast<VoxelType>(t);
    throw Error(std::string(what) + ": unknown voxel type '" + std::string(name) +
                "' (expected u8, i8, u16, i16, u32, i32, f32 or f64)");
}

std::size_t type_size(VoxelType t) {
    switch (t) {
        case VoxelType::u8:
        case VoxelType::i8:
            return 1;
        case VoxelType::u16:
        case VoxelType::i16:
            return 2;
        case VoxelType::u32:
        case VoxelType::i32:
        case VoxelType::f32:
            return 4;
        case VoxelType::f64:
            return 8;
    }
    return 1;
}

double Volume::value(std::size_t i, std::size_t j, std::size_t k) const {
    return visit(*this, [&](auto view) { return view.value(i, j, k); });
}

const void* Volume::data() const {
    if (external) return external.get();
    return std::visit([](const auto& vec) -> const void* { return vec.data(); }, voxels);
}
void* Volume::data() {
    if (external) throw Error(source + ": the volume views external memory, which isokit does not write");
    return std::visit([](auto& vec) -> void* { return vec.data(); }, voxels);
}

std::size_t physical_memory_bytes() {
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long page = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page <= 0) return std::numeric_limits<std::size_t>::max();
    return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page);
}

void validate_geometry(const Dims& dims, const Vec3& spacing, std::string_view what) {
    std::size_t count = 1;
    for (int a = 0; a < 3; ++a) {
        if (dims[a] == 0) {
            std::ostringstream m;
            m << what << ": dimension "
              << "xyz"[a] << " is 0; every dimension must be at least 1";
            throw Error(m.str());
        }
        if (count > std::numeric_limits<std::size_t>::max() / dims[a]) {
            std::ostringstream m;
            m << what << ": dimensions " << dims[0] << " x " << dims[1] << " x " << dims[2]
              << " overflow the voxel count";
            throw Error(m.str());
        }
        count *= dims[a];
        if (!std::isfinite(spacing[a]) || spacing[a] <= 0) {
            std::ostringstream m;
            m << what << ": spacing along "
              << "xyz"[a] << " is " << spacing[a] << "; it must be finite and greater than 0";
            throw Error(m.str());
        }
    }
}

std::size_t check_voxel_budget(Dims dims, VoxelType type, std::string_view what, std::size_t max_bytes) {
    validate_geometry(dims, {1, 1, 1}, what);
    const std::size_t count = dims[0] * dims[1] * dims[2];
    const std::size_t size = type_size(type);
    const bool machine_limit = max_bytes == 0;
    if (machine_limit) max_bytes = physical_memory_bytes();
    if (count > max_bytes / size) {
        std::ostringstream m;
        m << what << ": " << dims[0] << " x " << dims[1] << " x " << dims[2] << " " << type_name(type)
          << " voxels need " << (static_cast<double>(count) * size / (1 << 20)) << " MiB, more than the limit of "
          << (static_cast<double>(max_bytes) / (1 << 20)) << " MiB"
          << (machine_limit ? " (this machine's memory; --max-memory sets the limit)" : " (--max-memory)");
        throw Error(m.str());
    }
    return count * size;
}

void release_voxels(Volume& v) {
    v.external.reset();
    std::visit([](auto& voxels) { std::decay_t<decltype(voxels)>().swap(voxels); }, v.voxels);
}

Volume make_volume(Dims dims, VoxelType type, std::string_view what, std::size_t max_bytes) {
    check_voxel_budget(dims, type, what, max_bytes);
    const std::size_t count = dims[0] * dims[1] * dims[2];
    Volume v;
    v.dims = dims;
    switch (type) {
        case VoxelType::u8:
            v.voxels = std::vector<std::uint8_t>(count);
            break;
        case VoxelType::i8:
            v.voxels = std::vector<std::int8_t>(count);
            break;
        case VoxelType::u16:
            v.voxels = std::vector<std::uint16_t>(count);
            break;
        case VoxelType::i16:
            v.voxels = std::vector<std::int16_t>(count);
            break;
        case VoxelType::u32:
            v.voxels = std::vector<std::uint32_t>(count);
            break;
        case VoxelType::i32:
            v.voxels = std::vector<std::int32_t>(count);
            break;
        case VoxelType::f32:
            v.voxels = std::vector<float>(count);
            break;
        case VoxelType::f64:
            v.voxels = std::vector<double>(count);
            break;
    }
    return v;
}

template <class T>
Volume external_volume(const T* data, Dims dims, std::shared_ptr<const void> owner, std::string_view what) {
    validate_geometry(dims, {1, 1, 1}, what);
    if (data == nullptr) throw Error(std::string(what) + ": no voxel memory given");
    if (reinterpret_cast<std::uintptr_t>(data) % alignof(T) != 0)
        throw Error(std::string(what) + ": voxel memory is not aligned for " +
                    std::string(type_name(voxel_type_of<T>::value)));
    Volume v;
    v.dims = dims;
    v.voxels = std::vector<T>();
    // The aliasing constructor: the pointer is `data`, the ownership `owner`'s.
    v.external = std::shared_ptr<const void>(std::move(owner), data);
    v.source = std::string(what);
    return v;
}
template Volume external_volume(const std::uint8_t*, Dims, std::shared_ptr<const void>, std::string_view);
template Volume external_volume(const std::int8_t*, Dims, std::shared_ptr<const void>, std::string_view);
template Volume external_volume(const std::uint16_t*, Dims, std::shared_ptr<const void>, std::string_view);
template Volume external_volume(const std::int16_t*, Dims, std::shared_ptr<const void>, std::string_view);
template Volume external_volume(const std::uint32_t*, Dims, std::shared_ptr<const void>, std::string_view);
template Volume external_volume(const std::int32_t*, Dims, std::shared_ptr<const void>, std::string_view);
template Volume external_volume(const float*, Dims, std::shared_ptr<const void>, std::string_view);
template Volume external_volume(const double*, Dims, std::shared_ptr<const void>, std::string_view);

Volume external_volume(VoxelType type, const void* data, Dims dims, std::shared_ptr<const void> owner,
                       std::string_view what) {
    switch (type) {
        case VoxelType::u8:
            return external_volume(static_cast<const std::uint8_t*>(data), dims, std::move(owner), what);
        case VoxelType::i8:
            return external_volume(static_cast<const std::int8_t*>(data), dims, std::move(owner), what);
        case VoxelType::u16:
            return external_volume(static_cast<const std::uint16_t*>(data), dims, std::move(owner), what);
        case VoxelType::i16:
            return external_volume(static_cast<const std::int16_t*>(data), dims, std::move(owner), what);
        case VoxelType::u32:
            return external_volume(static_cast<const std::uint32_t*>(data), dims, std::move(owner), what);
        case VoxelType::i32:
            return external_volume(static_cast<const std::int32_t*>(data), dims, std::move(owner), what);
        case VoxelType::f32:
            return external_volume(static_cast<const float*>(data), dims, std::move(owner), what);
        case VoxelType::f64:
            return external_volume(static_cast<const double*>(data), dims, std::move(owner), what);
    }
    throw Error(std::string(what) + ": unknown voxel type");
}

namespace {

// The first non-finite voxel in index order (the message names it); only called once one is known
// to exist, so its serial scan costs nothing on good data.
template <class T>
[[noreturn]] void throw_first_non_finite(const VolumeView<T>& view, std::string_view what) {
    const std::size_t n = view.dims[0] * view.dims[1] * view.dims[2];
    std::size_t idx = 0;
    while (idx + 1 < n && std::isfinite(view.data[idx])) ++idx;
    const std::size_t i = idx % view.dims[0], j = (idx / view.dims[0]) % view.dims[1],
                      k = idx / (view.dims[0] * view.dims[1]);
    std::ostringstream m;
    m << what << ": voxel (" << i << ", " << j << ", " << k << ") is " << view.data[idx]
      << "; isokit needs finite values (replace NaN/Inf before extracting)";
    throw Error(m.str());
}

template <class T>
struct StoredRange {
    T lo, hi;
    bool finite;
};

// Min, max and finiteness of data[begin, end) in one sweep. Independent lanes let the compiler
// vectorise without reassociating floats; x - x is 0 for every finite float and NaN for NaN and
// Inf, so one accumulated flag catches both without a branch (NaN never wins a comparison).
template <class T>
StoredRange<T> stored_range(const T* data, std::size_t begin, std::size_t end) {
    constexpr std::size_t kLanes = 16;
    T lo[kLanes], hi[kLanes], flag[kLanes];
    for (std::size_t l = 0; l < kLanes; ++l) lo[l] = hi[l] = data[begin], flag[l] = 0;
    auto step = [&](std::size_t l, T x) {
        lo[l] = x < lo[l] ? x : lo[l];
        hi[l] = x > hi[l] ? x : hi[l];
        if constexpr (std::is_floating_point_v<T>) flag[l] += x - x;
    };
    std::size_t idx = begin;
    for (; idx + kLanes <= end; idx += kLanes)
        for (std::size_t l = 0; l < kLanes; ++l) step(l, data[idx + l]);
    for (std::size_t l = 0; idx < end; ++idx, ++l) step(l, data[idx]);
    StoredRange<T> r{lo[0], hi[0], true};
    for (std::size_t l = 0; l < kLanes; ++l) {
        r.lo = lo[l] < r.lo ? lo[l] : r.lo;
        r.hi = hi[l] > r.hi ? hi[l] : r.hi;
        r.finite = r.finite && flag[l] == 0;
    }
    return r;
}

// The sweep in parallel over blocks of the voxel array; min and max do not depend on how the
// blocks are split, so neither does the result.
template <class T>
StoredRange<T> parallel_stored_range(const VolumeView<T>& view) {
    const std::size_t n = view.dims[0] * view.dims[1] * view.dims[2];
    constexpr std::size_t kBlock = std::size_t(1) << 16;
    if (n <= kBlock) return stored_range(view.data, 0, n);
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, (n + kBlock - 1) / kBlock), stored_range(view.data, 0, 1),
        [&](const tbb::blocked_range<std::size_t>& r, StoredRange<T> acc) {
            const StoredRange<T> b = stored_range(view.data, r.begin() * kBlock, std::min(n, r.end() * kBlock));
            return StoredRange<T>{b.lo < acc.lo ? b.lo : acc.lo, b.hi > acc.hi ? b.hi : acc.hi, acc.finite && b.finite};
        },
        [](const StoredRange<T>& a, const StoredRange<T>& b) {
            return StoredRange<T>{b.lo < a.lo ? b.lo : a.lo, b.hi > a.hi ? b.hi : a.hi, a.finite && b.finite};
        });
}

}  // namespace

void check_finite(const Volume& v, std::string_view what) {
    if (v.type() == VoxelType::f32 || v.type() == VoxelType::f64) (void)value_range(v, what);
}

std::array<double, 2> value_range(const Volume& v, std::string_view what) {
    return visit(v, [&](auto view) {
        if (v.voxel_count() == 0) return std::array<double, 2>{0, 0};
        const auto r = parallel_stored_range(view);
        if (!r.finite) throw_first_non_finite(view, what);
        double a = view.scale * static_cast<double>(r.lo) + view.offset;
        double b = view.scale * static_cast<double>(r.hi) + view.offset;
        if (a > b) std::swap(a, b);
        return std::array<double, 2>{a, b};
    });
}

}  // namespace isokit
