#include "input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "isokit/error.hpp"

namespace isokit::io {

InputFile::InputFile(std::string path) : InputFile(path, path) {}

InputFile::InputFile(std::string path, std::string where) : path_(std::move(path)), where_(std::move(where)) {
    file_ = std::fopen(path_.c_str(), "rb");
    if (!file_) throw Error(where_ + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fileno(file_), &st) != 0) {
        const int err = errno;
        std::fclose(file_);
        throw Error(where_ + ": cannot open: " + std::strerror(err));
    }
    if (!S_ISREG(st.st_mode)) {
        std::fclose(file_);
        throw Error(where_ + ": cannot open: not a regular file");
    }
    size_ = static_cast<std::uint64_t>(st.st_size);
}

InputFile::~InputFile() {
    if (file_) std::fclose(file_);
}

void InputFile::seek(std::uint64_t offset) {
    if (::fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0)
        throw Error(where_ + ": cannot seek to byte " + std::to_string(offset) + ": " + std::strerror(errno));
}

std::size_t InputFile::read_some(void* out, std::size_t n) {
    const std::size_t got = std::fread(out, 1, n, file_);
    if (got < n && std::ferror(file_)) throw Error(where_ + ": read failed: " + std::strerror(errno));
    return got;
}

void InputFile::read_exact(void* out, std::size_t n, const char* what) {
    const std::size_t got = read_some(out, n);
    if (got != n)
        throw Error(where_ + ": " + what + " ends after " + std::to_string(got) + " of " + std::to_string(n) +
                    " bytes (" + std::to_string(n - got) + " missing)");
}

std::vector<char> read_whole_file(const std::string& path) {
    InputFile file(path);
    std::vector<char> data(static_cast<std::size_t>(file.size()));
    file.read_exact(data.data(), data.size(), "the file");
    return data;
}

}  // namespace isokit::io
