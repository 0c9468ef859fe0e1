#pragma once
// Large scratch and voxel memory that nobody pays to zero. On virtual machines the first touch of
// each 4 KiB page costs about 10 us, more than filling it, so a block that spans a 2 MiB huge page
// is aligned to one and advised to transparent huge pages: its first touches fault once per 2 MiB.
#include <cstddef>
#include <memory>

namespace isokit {

// `bytes` of uninitialised memory (64-byte aligned; 2 MiB aligned and huge-page advised from
// 2 MiB up), freed when the last owner goes. Throws std::bad_alloc when the memory is not there.
std::shared_ptr<void> uninitialized_buffer(std::size_t bytes);

}  // namespace isokit
