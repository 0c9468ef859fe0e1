#pragma once
// Helpers of the reader tests: a private temporary folder, files written byte by byte, gzip and
// zlib streams made without linking zlib, and an assertion that an Error names what it should.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

#include "isokit/error.hpp"
#include "isokit/io/read_volume.hpp"

namespace isokit::test {

inline std::string data_dir() { return std::string(ISOKIT_SOURCE_DIR) + "/samples/data"; }
inline std::string sample(const std::string& name) { return data_dir() + "/" + name; }

class TempDir {
public:
    TempDir() {
        std::string templ = (std::filesystem::temp_directory_path() / "isokit-io-XXXXXX").string();
        if (!::mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
        path_ = templ;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
    std::filesystem::path path_;
};

inline void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    REQUIRE(out.good());
}

inline std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in.good());
    return std::string(std::istreambuf_iterator<char>(in), {});
}

inline std::string bytes_of(const void* data, std::size_t n) { return std::string(static_cast<const char*>(data), n); }

// A gzip stream of `bytes`, taken from the body of a gzip NRRD written by write_nrrd.
inline std::string gzip_of(const std::string& bytes, const std::string& scratch) {
    Volume v = make_volume({bytes.size(), 1, 1}, VoxelType::u8);
    std::memcpy(v.data(), bytes.data(), bytes.size());
    write_nrrd(v, scratch, true);
    const std::string file = read_file(scratch);
    const auto body = file.find("\n\n");
    REQUIRE(body != std::string::npos);
    return file.substr(body + 2);
}

// A zlib (RFC 1950) stream of `bytes` in stored (uncompressed) deflate blocks.
inline std::string zlib_stored_of(const std::string& bytes) {
    std::string out = "\x78\x01";
    std::size_t at = 0;
    do {
        const std::size_t n = std::min<std::size_t>(65535, bytes.size() - at);
        const bool last = at + n == bytes.size();
        out += static_cast<char>(last ? 1 : 0);
        out += static_cast<char>(n & 0xff);
        out += static_cast<char>(n >> 8);
        out += static_cast<char>(~n & 0xff);
        out += static_cast<char>((~n >> 8) & 0xff);
        out += bytes.substr(at, n);
        at += n;
    } while (at < bytes.size());
    std::uint32_t a = 1, b = 0;  // Adler-32
    for (unsigned char c : bytes) {
        a = (a + c) % 65521;
        b = (b + a) % 65521;
    }
    const std::uint32_t adler = (b << 16) | a;
    for (int s = 24; s >= 0; s -= 8) out += static_cast<char>((adler >> s) & 0xff);
    return out;
}

// Runs `f`, which must throw isokit::Error whose message contains every one of `words`.
template <class F>
void require_error(F&& f, std::initializer_list<std::string> words) {
    try {
        f();
    } catch (const Error& e) {
        const std::string message = e.what();
        INFO("message: " << message);
        for (const auto& w : words) CHECK_THAT(message, Catch::Contains(w));
        return;
    }
    FAIL("expected isokit::Error containing " << *words.begin());
}

}  // namespace isokit::test
