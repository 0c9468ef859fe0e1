#include "byte_swap.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace isokit::io {

namespace {
// memcpy keeps this free of alignment and aliasing assumptions; compilers turn it into bswap.
template <class U, U (*Swap)(U)>
void swap_all(unsigned char* p, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i, p += sizeof(U)) {
        U u;
        std::memcpy(&u, p, sizeof(U));
        u = Swap(u);
        std::memcpy(p, &u, sizeof(U));
    }
}
std::uint16_t bswap16(std::uint16_t u) { return __builtin_bswap16(u); }
std::uint32_t bswap32(std::uint32_t u) { return __builtin_bswap32(u); }
std::uint64_t bswap64(std::uint64_t u) { return __builtin_bswap64(u); }
}  // namespace

void swap_bytes(void* data, std::size_t count, std::size_t element_size) {
    auto* p = static_cast<unsigned char*>(data);
    switch (element_size) {
        case 2:
            swap_all<std::uint16_t, bswap16>(p, count);
            break;
        case 4:
            swap_all<std::uint32_t, bswap32>(p, count);
            break;
        case 8:
            swap_all<std::uint64_t, bswap64>(p, count);
            break;
        default:
            break;  // single bytes have no order
    }
}

void parallel_to_native(void* data, std::size_t count, std::size_t element_size, Endian file) {
    if (file == native_endian() || element_size == 1) return;
    constexpr std::size_t kBlock = std::size_t(1) << 18;  // elements a task
    auto* p = static_cast<unsigned char*>(data);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, (count + kBlock - 1) / kBlock), [&](const auto& r) {
        const std::size_t begin = r.begin() * kBlock, end = std::min(count, r.end() * kBlock);
        swap_bytes(p + begin * element_size, end - begin, element_size);
    });
}

}  // namespace isokit::io
