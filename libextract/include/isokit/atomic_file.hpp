#pragma once
// Writes a file so that readers see either the old file or the complete new one, never a part:
// the bytes go to a temporary file in the target's folder, which commit() flushes and renames over
// the target. The disk write of every byte has started when commit() renames (the allocation that
// ext4 forces at a rename over a file anyway), but by default commit() does not wait for the disk,
// as other tools' writers do not: a durable file (fsync before the rename: on the disk when commit
// returns, a failing device reported) costs the flush of the device, 8-12 ms for an 11 MB PLY
// here and the whole disk write for a large one (issue 16). If commit() is never reached (an error, an exception) the temporary is removed and
// the previous file is untouched. A target that exists and is not a regular file is never renamed
// over: character devices and FIFOs (/dev/null, /dev/stdout) are written directly; anything else
// (a directory) is refused.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace isokit {

class AtomicFile {
public:
    // Opens the temporary file; throws Error naming `path` if its folder is missing or unwritable.
    // `durable`: sync() and commit() wait until the bytes are on the disk (fsync).
    explicit AtomicFile(std::string path, bool durable = false);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // Appends bytes; throws Error naming the path on any failure (disk full, file-size limit).
    void write(const void* data, std::size_t size);
    void write(std::string_view text) { write(text.data(), text.size()); }
    // Writes bytes at `offset` from the file's start, for writers that fill places computed up
    // front (a streamed PLY's vertex and face sections); a gap left reads as zero bytes. Regular
    // files only (Error for a device or FIFO). Throws Error like write().
    void write_at(std::uint64_t offset, const void* data, std::size_t size);
    // Flushes (and, durable, syncs) what was written so far without renaming; throws Error naming
    // the path on failure. Lets a caller that commits several files together (a .gltf and its .bin) meet every
    // write error before it renames any of them.
    void sync();
    // Flushes, starts the disk write of the rest (durable: waits for it) and renames into place;
    // throws Error naming the path on failure.
    void commit();

    const std::string& path() const { return path_; }

private:
    void start_writeback(std::uint64_t end);

    std::string path_, temp_;
    std::FILE* file_ = nullptr;
    bool direct_ = false;  // writing straight to a device or FIFO
    bool durable_ = false;
    bool committed_ = false;
    std::uint64_t appended_ = 0;     // bytes written by write()
    std::uint64_t written_back_ = 0;  // bytes whose writeback to disk has been started
};

// Convenience: the whole content at once.
void write_file_atomically(const std::string& path, std::string_view content, bool durable = false);

}  // namespace isokit
