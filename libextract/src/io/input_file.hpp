#pragma once
// A regular file opened for reading, with its size known up front so that every reader can check
// header fields against the bytes really present before it allocates anything.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace isokit::io {

class InputFile {
public:
    // Throws Error "<path>: cannot open: <reason>" (missing, unreadable, a folder, ...).
    explicit InputFile(std::string path);
    ~InputFile();
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;

    const std::string& path() const { return path_; }
    std::uint64_t size() const { return size_; }

    void seek(std::uint64_t offset);
    // Up to `n` bytes; fewer only at the end of the file. Throws Error on an I/O error.
    std::size_t read_some(void* out, std::size_t n);
    // Exactly `n` bytes or Error "<path>: <what> ends after k of n bytes".
    void read_exact(void* out, std::size_t n, const char* what);

private:
    std::string path_;
    std::FILE* file_ = nullptr;
    std::uint64_t size_ = 0;
};

}  // namespace isokit::io
