#include "isokit/uninitialized_buffer.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <new>

namespace isokit {

std::shared_ptr<void> uninitialized_buffer(std::size_t bytes) {
    constexpr std::size_t kHuge = std::size_t(2) << 20;
    const std::size_t align = bytes >= kHuge ? kHuge : 64;
    const std::size_t rounded = (std::max<std::size_t>(bytes, 1) + align - 1) / align * align;
    void* p = std::aligned_alloc(align, rounded);
    if (!p) throw std::bad_alloc();
#ifdef __linux__
    if (align == kHuge) ::madvise(p, rounded, MADV_HUGEPAGE);  // advice only: the memory works without
#endif
    return std::shared_ptr<void>(p, [](void* q) { std::free(q); });
}

}  // namespace isokit
