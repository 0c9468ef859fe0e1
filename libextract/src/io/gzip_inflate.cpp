#include "gzip_inflate.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>

#include "isokit/error.hpp"

namespace isokit::io {

void check_inflatable(const std::string& path, std::uint64_t compressed, std::uint64_t promised, const char* what) {
    if (compressed >= std::numeric_limits<std::uint64_t>::max() / max_inflate_ratio) return;
    if (compressed * max_inflate_ratio < promised)
        throw Error(path + ": " + what + ": " + std::to_string(compressed) +
                    " bytes of gzip data cannot inflate to the " + std::to_string(promised) +
                    " bytes the header promises (the data is short or the sizes are wrong)");
}

bool starts_with_gzip_magic(InputFile& file, std::uint64_t offset) {
    if (file.size() < offset + 2) return false;
    unsigned char magic[2];
    file.seek(offset);
    return file.read_some(magic, 2) == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
}

struct GzipReader::State {
    z_stream z{};
};

GzipReader::GzipReader(InputFile& file, std::uint64_t start, std::uint64_t length)
    // The input buffer need not exceed the compressed bytes: a small file (a header, a fuzz input)
    // then costs no 256 KiB allocation and clearing.
    : file_(file),
      remaining_(length),
      in_(static_cast<std::size_t>(std::clamp<std::uint64_t>(length, 64, std::uint64_t{1} << 18))),
      z_(std::make_unique<State>()) {
    file_.seek(start);
    // 15 + 32: the largest window, with automatic detection of a gzip or zlib header.
    if (inflateInit2(&z_->z, 15 + 32) != Z_OK) throw Error(file_.where() + ": cannot start zlib");
}

GzipReader::~GzipReader() { inflateEnd(&z_->z); }

bool GzipReader::refill() {
    if (remaining_ == 0) return false;
    // Keep unread input (at most a byte or two when peeking at a member header) at the front.
    const std::size_t kept = z_->z.avail_in;
    if (kept > 0) std::memmove(in_.data(), z_->z.next_in, kept);
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(in_.size() - kept, remaining_));
    const std::size_t got = file_.read_some(in_.data() + kept, want);
    remaining_ = got < want ? 0 : remaining_ - got;
    z_->z.next_in = in_.data();
    z_->z.avail_in = static_cast<uInt>(kept + got);
    return got > 0;
}

std::size_t GzipReader::inflate_into(unsigned char* out, std::size_t n) {
    z_stream& z = z_->z;
    std::size_t produced = 0;
    while (produced < n && !ended_) {
        if (z.avail_in == 0) refill();
        const std::size_t chunk = std::min<std::size_t>(n - produced, std::numeric_limits<uInt>::max() / 2);
        z.next_out = out + produced;
        z.avail_out = static_cast<uInt>(chunk);
        const int ret = inflate(&z, Z_NO_FLUSH);
        produced += chunk - z.avail_out;
        if (ret == Z_STREAM_END) {
            // Another gzip member may follow (files written by concatenating gzip outputs).
            if (z.avail_in < 2) refill();
            if (z.avail_in >= 2 && z.next_in[0] == 0x1f && z.next_in[1] == 0x8b) {
                inflateReset(&z);
            } else {
                ended_ = true;  // anything after the last member is not part of the stream
            }
        } else if (ret == Z_BUF_ERROR) {
            if (z.avail_in == 0 && remaining_ == 0)
                throw Error(file_.where() + ": gzip data is cut short: the stream ends after " +
                            std::to_string(inflated_ + produced) + " inflated bytes, before its end marker");
        } else if (ret == Z_DATA_ERROR || ret == Z_NEED_DICT || ret == Z_STREAM_ERROR) {
            throw Error(file_.where() + ": corrupt gzip data (zlib: " + (z.msg ? z.msg : "invalid stream") +
                        ") after " + std::to_string(inflated_ + produced) + " inflated bytes");
        } else if (ret == Z_MEM_ERROR) {
            throw Error(file_.where() + ": out of memory while inflating gzip data");
        }
    }
    inflated_ += produced;
    return produced;
}

void GzipReader::read_exact(void* out, std::size_t n, const char* what) {
    const std::uint64_t before = inflated_;
    const std::size_t got = inflate_into(static_cast<unsigned char*>(out), n);
    if (got != n)
        throw Error(file_.where() + ": " + what + ": gzip data ends after " + std::to_string(before + got) +
                    " inflated bytes, " + std::to_string(n - got) + " short of what the header promises");
}

void GzipReader::skip(std::uint64_t n, const char* what) {
    std::array<unsigned char, 1 << 16> scratch;
    while (n > 0) {
        const std::size_t chunk = static_cast<std::size_t>(std::min<std::uint64_t>(n, scratch.size()));
        read_exact(scratch.data(), chunk, what);
        n -= chunk;
    }
}

std::uint64_t GzipReader::skip_to_end() {
    std::array<unsigned char, 1 << 16> scratch;
    while (inflate_into(scratch.data(), scratch.size()) > 0) {}
    return inflated_;
}

bool GzipReader::at_end() {
    unsigned char probe;
    return inflate_into(&probe, 1) == 0;
}

}  // namespace isokit::io
