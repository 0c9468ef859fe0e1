#pragma once
// Byte order of stored voxels. Volumes always hold native-order values; files may hold either.
#include <bit>
#include <cstddef>

#include "isokit/io/read_volume.hpp"

namespace isokit::io {

constexpr Endian native_endian() { return std::endian::native == std::endian::big ? Endian::big : Endian::little; }

// Reverses the bytes of each of `count` elements of `element_size` (1, 2, 4 or 8) bytes in place.
void swap_bytes(void* data, std::size_t count, std::size_t element_size);

// Converts `count` elements between `file` order and native order (the same operation both ways).
inline void to_native(void* data, std::size_t count, std::size_t element_size, Endian file) {
    if (file != native_endian()) swap_bytes(data, count, element_size);
}

// to_native over blocks of the array on all cores (the same bytes for any thread count).
void parallel_to_native(void* data, std::size_t count, std::size_t element_size, Endian file);

}  // namespace isokit::io
