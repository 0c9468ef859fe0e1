#include "isokit/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>

#include "isokit/error.hpp"

namespace isokit {

namespace {
constexpr std::uint64_t kWritebackStep = std::uint64_t(4) << 20;  // start the disk write every 4 MiB

std::string describe_errno(int err) { return std::strerror(err); }

std::string folder_of(const std::string& path) {
    const auto parent = std::filesystem::path(path).parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}
}  // namespace

AtomicFile::AtomicFile(std::string path, bool durable) : path_(std::move(path)), durable_(durable) {
    // A file-size limit must surface as a write error (EFBIG) naming the file, not kill the process.
    std::signal(SIGXFSZ, SIG_IGN);
    struct stat st {};
    if (::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
        if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
            direct_ = true;
            file_ = std::fopen(path_.c_str(), "wb");
            if (!file_) throw Error(path_ + ": cannot open for writing: " + describe_errno(errno));
            return;
        }
        throw Error(path_ + ": exists and is not a regular file; refusing to replace it");
    }
    const std::string folder = folder_of(path_);
    struct stat dst {};
    if (::stat(folder.c_str(), &dst) != 0 || !S_ISDIR(dst.st_mode))
        throw Error(path_ + ": cannot write: folder '" + folder + "' does not exist");
    std::string templ = folder + "/." + std::filesystem::path(path_).filename().string() + ".tmp-XXXXXX";
    const int fd = ::mkstemp(templ.data());
    if (fd < 0) throw Error(path_ + ": cannot write in folder '" + folder + "': " + describe_errno(errno));
    // mkstemp creates 0600; give the file the permissions an ordinary create would.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    temp_ = templ;
    file_ = ::fdopen(fd, "wb");
    if (!file_) {
        ::close(fd);
        ::unlink(temp_.c_str());
        throw Error(path_ + ": cannot open temporary file: " + describe_errno(errno));
    }
}

AtomicFile::~AtomicFile() {
    if (file_) std::fclose(file_);
    if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
}

void AtomicFile::write(const void* data, std::size_t size) {
    if (size == 0) return;
    if (!file_) throw Error(path_ + ": write after close");
    if (std::fwrite(data, 1, size, file_) != size) throw Error(path_ + ": write failed: " + describe_errno(errno));
    appended_ += size;
    if (appended_ - written_back_ >= kWritebackStep) start_writeback(appended_);
}

// The disk write of what is already written starts now, while the caller packs the rest: a durable
// commit then waits mostly for the tail (Marschner-Lobb 512^3 PLY, 100 MB: write stage 0.13-0.16
// -> 0.12 s), and by a rename without fsync every block is allocated and on its way. Advice only:
// failures are ignored here (a durable commit's fsync reports them).
void AtomicFile::start_writeback(std::uint64_t end) {
#ifdef __linux__
    if (direct_ || std::fflush(file_) != 0) return;
    (void)::sync_file_range(fileno(file_), off_t(written_back_), off_t(end - written_back_), SYNC_FILE_RANGE_WRITE);
#endif
    written_back_ = end;
}

void AtomicFile::write_at(std::uint64_t offset, const void* data, std::size_t size) {
    if (!file_) throw Error(path_ + ": write after close");
    if (direct_) throw Error(path_ + ": is not a regular file; this output is written at offsets and needs one");
    if (std::fflush(file_) != 0) throw Error(path_ + ": write failed: " + describe_errno(errno));
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t done = 0; done < size;) {
        const ssize_t r = ::pwrite(fileno(file_), p + done, size - done, off_t(offset + done));
        if (r <= 0) throw Error(path_ + ": write failed: " + describe_errno(r < 0 ? errno : ENOSPC));
        done += std::size_t(r);
    }
}

void AtomicFile::sync() {
    if (!file_) throw Error(path_ + ": sync after close");
    if (std::fflush(file_) != 0) throw Error(path_ + ": write failed: " + describe_errno(errno));
    if (durable_ && !direct_ && ::fsync(fileno(file_)) != 0)
        throw Error(path_ + ": sync failed: " + describe_errno(errno));
}

void AtomicFile::commit() {
    if (!file_) throw Error(path_ + ": commit after close");
    const bool flushed = std::fflush(file_) == 0;
    const int err = errno;
    if (!flushed) throw Error(path_ + ": write failed: " + describe_errno(err));
    if (durable_ && !direct_ && ::fsync(fileno(file_)) != 0)
        throw Error(path_ + ": sync failed: " + describe_errno(errno));
    if (!durable_) start_writeback(appended_);
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!closed) throw Error(path_ + ": close failed: " + describe_errno(errno));
    if (!direct_ && std::rename(temp_.c_str(), path_.c_str()) != 0)
        throw Error(path_ + ": cannot rename into place: " + describe_errno(errno));
    committed_ = true;
}

void write_file_atomically(const std::string& path, std::string_view content, bool durable) {
    AtomicFile f(path, durable);
    f.write(content);
    f.commit();
}

}  // namespace isokit
