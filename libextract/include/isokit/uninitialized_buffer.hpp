#pragma once
// Large scratch and voxel memory that nobody pays to zero. On virtual machines the first touch of
// each 4 KiB page costs about 10 us, more than filling it, so a block that spans a 2 MiB huge page
// is aligned to one and advised to transparent huge pages: its first touches fault once per 2 MiB.
#include <cstddef>
#include <memory>

namespace isokit {

inline constexpr std::size_t kHugePage = std::size_t(2) << 20;

// Whether a buffer's `bytes` inside one huge page are worth it: touched, a huge page holds all of
// its 2 MiB, so a buffer's first or last page goes huge only where the buffer fills at least 3/4
// of it (at most 0.5 MiB spare a buffer); a shorter stretch stays on 4 KiB pages and pays a fault
// a page instead (~1.8 ms a MiB here). With 1/2, the torus job's arrays held 1.5 MiB spare and
// its peak was 1.26x volume + mesh, 1.24x with 3/4, for 1.8 ms more (BENCHMARKS.md, issue 16).
constexpr bool worth_a_huge_page(std::size_t bytes) { return bytes >= kHugePage / 4 * 3; }

// `bytes` of uninitialised memory (64-byte aligned; 2 MiB aligned from 2 MiB up, and huge-page
// advised for its whole huge pages and a last one that is worth_a_huge_page), freed when the last
// owner goes. Throws std::bad_alloc when the memory is not there.
std::shared_ptr<void> uninitialized_buffer(std::size_t bytes);

}  // namespace isokit
