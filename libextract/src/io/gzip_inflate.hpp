#pragma once
// Bounded inflation of a gzip or zlib stream stored in part of a file. Readers ask for exactly the
// bytes their header promises, so a hostile stream can never make isokit inflate without bound.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "input_file.hpp"

namespace isokit::io {

// The largest ratio deflate can reach (a 258-byte match coded in 2 bits). A stream of n compressed
// bytes never inflates to more than n * 1032 bytes, which lets readers refuse a header that
// promises more than its file can hold before allocating the volume.
inline constexpr std::uint64_t max_inflate_ratio = 1032;

// Throws Error "<path>: <what>: ..." when `compressed` bytes cannot inflate to `promised` bytes.
void check_inflatable(const std::string& path, std::uint64_t compressed, std::uint64_t promised, const char* what);

// True when the two bytes at `offset` are the gzip magic 1f 8b.
bool starts_with_gzip_magic(InputFile& file, std::uint64_t offset = 0);

class GzipReader {
public:
    // Inflates the stream in bytes [start, start + length) of `file`; gzip and zlib headers are
    // both recognised, concatenated gzip members are read as one stream.
    GzipReader(InputFile& file, std::uint64_t start, std::uint64_t length);
    ~GzipReader();
    GzipReader(const GzipReader&) = delete;
    GzipReader& operator=(const GzipReader&) = delete;

    // Exactly `n` inflated bytes; Error naming the file for corrupt or truncated data.
    void read_exact(void* out, std::size_t n, const char* what);
    // Discards `n` inflated bytes (headers, byte skips) without allocating them.
    void skip(std::uint64_t n, const char* what);
    // Inflates and discards the rest of the stream; returns the total inflated size. For data
    // stored at the end of a stream (NRRD `byte skip: -1` over gzip), whose start needs the length.
    std::uint64_t skip_to_end();
    // Inflates at most one more byte: true when the stream ends here (its checksum verified).
    bool at_end();
    std::uint64_t inflated() const { return inflated_; }

private:
    std::size_t inflate_into(unsigned char* out, std::size_t n);  // 0 only at the end of the stream
    bool refill();

    InputFile& file_;
    std::uint64_t remaining_;  // compressed bytes not yet read from the file
    std::uint64_t inflated_ = 0;
    std::vector<unsigned char> in_;
    struct State;
    std::unique_ptr<State> z_;
    bool ended_ = false;
};

}  // namespace isokit::io
