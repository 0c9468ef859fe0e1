#pragma once
// A regular file opened for reading, with its size known up front so that every reader can check
// header fields against the bytes really present before it allocates anything. The one binary
// input layer of the volume readers (io) and the mesh readers (export).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace isokit::io {

class InputFile {
public:
    // Throws Error "<path>: cannot open: <reason>" (missing, unreadable, a folder, ...).
    explicit InputFile(std::string path);
    // For a file another one names (a detached data file): every message starts with `where`
    // instead of the path, e.g. "scan.mhd: data file 'scan.raw'", so the user sees both.
    InputFile(std::string path, std::string where);
    ~InputFile();
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;

    const std::string& path() const { return path_; }
    // The name error messages use: the path, or the `where` given at construction.
    const std::string& where() const { return where_; }
    std::uint64_t size() const { return size_; }

    void seek(std::uint64_t offset);
    // Up to `n` bytes; fewer only at the end of the file. Throws Error on an I/O error.
    std::size_t read_some(void* out, std::size_t n);
    // Exactly `n` bytes or Error "<path>: <what> ends after k of n bytes".
    void read_exact(void* out, std::size_t n, const char* what);
    // Exactly `n` bytes from byte `offset` (pread: safe from several threads at once, the read
    // position is untouched), or Error naming `what` and the file as changed while being read
    // (callers check the size before, so a short read means the file shrank).
    void read_at(void* out, std::size_t n, std::uint64_t offset, const char* what) const;

    // Bytes [offset, offset + n) of the file mapped read-only and faulted in (MAP_POPULATE), the
    // owner unmapping them; null where mapping is not safe or not possible: a filesystem other than
    // the local ones isokit knows (on NFS, SMB, FUSE a failed page read would raise SIGBUS instead
    // of a read error), or mmap refused. Only the size read at open is mapped, and the size is
    // checked again once the pages are in: a file shrunk by then gives Error naming it as changed
    // while being read. A shrink later still raises SIGBUS at the first access of a lost page (the
    // kernel drops even private pages on truncation), which the isokit command reports as an error.
    std::shared_ptr<const void> map(std::uint64_t offset, std::size_t n) const;

private:
    std::string path_;
    std::string where_;  // how messages name the file
    std::FILE* file_ = nullptr;
    std::uint64_t size_ = 0;
};

// The whole of a regular file, for the readers that parse in memory (PLY, glTF, in the export
// module). Throws Error like InputFile, and if the file is shorter than its size said.
std::vector<char> read_whole_file(const std::string& path);

}  // namespace isokit::io
