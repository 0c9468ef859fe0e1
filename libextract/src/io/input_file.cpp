#include "input_file.hpp"

#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/vfs.h>
#include <unistd.h>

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

void InputFile::read_at(void* out, std::size_t n, std::uint64_t offset, const char* what) const {
    auto* p = static_cast<char*>(out);
    std::size_t got = 0;
    while (got < n) {
        const ssize_t r = ::pread(fileno(file_), p + got, n - got, static_cast<off_t>(offset + got));
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) throw Error(where_ + ": read failed: " + std::strerror(errno));
        if (r == 0)
            throw Error(where_ + ": " + what + " ends at byte " + std::to_string(offset + got) + ", " +
                        std::to_string(n - got) + " bytes short: the file changed size while being read (it held " +
                        std::to_string(size_) + " bytes when opened)");
        got += static_cast<std::size_t>(r);
    }
}

namespace {
// Filesystems whose pages come from a local block device or memory: a mapping there fails only
// when the file is truncated. Anything else (NFS, SMB, FUSE, 9p, ...) is read with pread, where a
// failure is an error code rather than a signal.
bool mapping_is_safe(int fd) {
    struct statfs fs {};
    if (::fstatfs(fd, &fs) != 0) return false;
    switch (static_cast<unsigned long>(fs.f_type)) {
        case 0xEF53:      // ext2/3/4
        case 0x58465342:  // xfs
        case 0x9123683E:  // btrfs
        case 0x01021994:  // tmpfs
        case 0x794C7630:  // overlayfs (containers)
        case 0xF2F52010:  // f2fs
        case 0x2FC12FC1:  // zfs
            return true;
        default:
            return false;
    }
}
}  // namespace

std::shared_ptr<const void> InputFile::map(std::uint64_t offset, std::size_t n) const {
    const int fd = fileno(file_);
    if (n == 0 || offset + n > size_ || !mapping_is_safe(fd)) return nullptr;
    const auto page = static_cast<std::uint64_t>(::sysconf(_SC_PAGE_SIZE));
    const std::uint64_t start = offset / page * page;
    const std::size_t length = static_cast<std::size_t>(offset - start) + n;
    void* base = ::mmap(nullptr, length, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, static_cast<off_t>(start));
    if (base == MAP_FAILED) return nullptr;
    std::shared_ptr<const void> owner(base, [length](const void* p) { ::munmap(const_cast<void*>(p), length); });
    // The pages are in; a file that shrank before now would fault on them later, so stop here.
    struct stat st {};
    if (::fstat(fd, &st) != 0 || static_cast<std::uint64_t>(st.st_size) < offset + n)
        throw Error(where_ + ": the file changed size while being read: it held " + std::to_string(size_) +
                    " bytes when opened, now " + std::to_string(st.st_size) + "; the voxels need bytes " +
                    std::to_string(offset) + " to " + std::to_string(offset + n));
    return std::shared_ptr<const void>(std::move(owner), static_cast<const char*>(base) + (offset - start));
}

std::vector<char> read_whole_file(const std::string& path) {
    InputFile file(path);
    std::vector<char> data(static_cast<std::size_t>(file.size()));
    file.read_exact(data.data(), data.size(), "the file");
    return data;
}

}  // namespace isokit::io
