#include "isokit/uninitialized_buffer.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <new>

namespace isokit {

std::shared_ptr<void> uninitialized_buffer(std::size_t bytes) {
    const std::size_t align = bytes >= kHugePage ? kHugePage : 64;
    const std::size_t rounded = (std::max<std::size_t>(bytes, 1) + align - 1) / align * align;
    void* p = std::aligned_alloc(align, rounded);
    if (!p) throw std::bad_alloc();
#ifdef __linux__
    if (align == kHugePage) {
        std::size_t huge = bytes / kHugePage * kHugePage;
        if (worth_a_huge_page(bytes - huge)) huge += kHugePage;
        ::madvise(p, huge, MADV_HUGEPAGE);  // advice only: the memory works without
    }
#endif
    return std::shared_ptr<void>(p, [](void* q) { std::free(q); });
}

}  // namespace isokit
