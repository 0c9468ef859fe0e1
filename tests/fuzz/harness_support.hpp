#pragma once
// What the harnesses share. The readers take paths, so each input is written to a file in a private
// scratch folder (which also holds small data files that detached headers in the corpus name).
// The properties checked beyond "no crash, no leak, no sanitizer report":
//  - the only exception a reader throws is isokit::Error, and its message names the file (it
//    contains the scratch folder's path);
//  - a volume that is returned is consistent: dims >= 1, voxel storage of exactly nx*ny*nz
//    elements, finite positive spacing, finite origin.
// A violated property aborts, so libFuzzer records the input like any crash.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "isokit/error.hpp"
#include "isokit/volume.hpp"

namespace isokit::fuzz {

// Voxel memory allowed to a reader: far below libFuzzer's -rss_limit_mb, so that a header asking
// for too much is refused by the reader (an Error) instead of ending the run as out-of-memory.
inline constexpr std::size_t max_bytes = std::size_t{64} << 20;

[[noreturn]] inline void fail(const std::string& why) {
    std::fprintf(stderr, "isokit fuzz property violated: %s\n", why.c_str());
    std::fflush(stderr);
    std::abort();
}

// A folder of this process's own, removed when the process ends normally.
class Scratch {
public:
    Scratch();
    ~Scratch();
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;

    const std::string& dir() const { return dir_; }
    // Writes `size` bytes to dir()/name and returns that path.
    std::string write(const std::string& name, const void* data, std::size_t size) const;
    void remove(const std::string& name) const;

private:
    std::string dir_;
};

// The harness entry point receives no context, so the scratch folder lives in a function-local
// static (created on the first input, removed at exit).
Scratch& scratch();

// Aborts unless `v` is a consistent volume (see the top of this file). Also exercises
// value_range, which may throw Error for NaN/Inf voxels.
void check_volume(const Volume& v);

// Runs `read` (which returns a Volume), checks the volume, and accepts an isokit::Error whose
// message names a file in the scratch folder.
template <class Read>
void read_and_check(Read&& read) {
    try {
        const Volume v = read();
        check_volume(v);
    } catch (const Error& e) {
        const std::string message = e.what();
        if (message.find(scratch().dir()) == std::string::npos)
            fail("error message does not name the file: \"" + message + "\"");
    }
}

}  // namespace isokit::fuzz
