#include "isokit/stream/plane_source.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "../io/byte_swap.hpp"
#include "../io/gzip_inflate.hpp"
#include "../io/input_file.hpp"
#include "isokit/error.hpp"

namespace isokit {

namespace {

std::string errno_text() { return std::strerror(errno); }

// Inflates the voxels of a gzip stream into a new file in TMPDIR; returns its path. Bounded memory:
// one buffer of a few MiB.
std::string inflate_to_temp(const VoxelLayout& layout, std::uint64_t bytes) {
    // As for every output (atomic_file.cpp): a file-size limit is an error to report, not a signal.
    std::signal(SIGXFSZ, SIG_IGN);
    const std::filesystem::path dir = std::filesystem::temp_directory_path();
    std::string temp = (dir / "isokit-planes-XXXXXX").string();
    const int fd = ::mkstemp(temp.data());
    if (fd < 0) throw Error(layout.where + ": cannot create a temporary file in " + dir.string() + ": " + errno_text());
    try {
        io::InputFile file(layout.file, layout.where);
        io::GzipReader gz(file, layout.offset, layout.stream_bytes);
        gz.skip(layout.inflated_skip, "bytes before the voxels");
        std::vector<unsigned char> buf(std::size_t(4) << 20);
        for (std::uint64_t done = 0; done < bytes;) {
            const std::size_t n = std::size_t(std::min<std::uint64_t>(buf.size(), bytes - done));
            gz.read_exact(buf.data(), n, "voxel data");
            for (std::size_t w = 0; w < n;) {
                const ssize_t r = ::write(fd, buf.data() + w, n - w);
                if (r < 0)
                    throw Error(layout.where + ": cannot write the inflated voxels to " + temp + ": " + errno_text());
                w += std::size_t(r);
            }
            done += n;
        }
    } catch (...) {
        ::close(fd);
        ::unlink(temp.c_str());
        throw;
    }
    ::close(fd);
    return temp;
}

}  // namespace

PlaneSource::PlaneSource(const std::string& path, const std::optional<RawOptions>& raw) {
    ReadOptions options;
    options.layout = &layout_;
    geometry_ = read_volume(path, raw, options);
    if (geometry_.source.empty()) geometry_.source = path;
    std::string file = layout_.file;
    if (layout_.gzip) {
        temp_ = inflate_to_temp(layout_, std::uint64_t(geometry_.voxel_count()) * type_size(geometry_.type()));
        file = temp_;
        layout_.offset = 0;
    }
    fd_ = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw Error(layout_.where + ": cannot open: " + errno_text());
    if (layout_.endian == io::native_endian() && layout_.offset % type_size(geometry_.type()) == 0)
        mapper_ = std::make_unique<io::InputFile>(file, layout_.where);
    // Each pass reads the file once from front to back.
    (void)::posix_fadvise(fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
    drop_behind_ = geometry_.voxel_count() * type_size(geometry_.type()) > physical_memory_bytes() / 2;
}

PlaneSource::~PlaneSource() {
    if (fd_ >= 0) ::close(fd_);
    if (!temp_.empty()) ::unlink(temp_.c_str());
}

void PlaneSource::read_planes(std::size_t first, std::size_t count, void* out) {
    const std::size_t bytes = count * plane_bytes();
    const off_t at = off_t(layout_.offset + std::uint64_t(first) * plane_bytes());
    auto* p = static_cast<unsigned char*>(out);
    for (std::size_t done = 0; done < bytes;) {
        const ssize_t r = ::pread(fd_, p + done, bytes - done, at + off_t(done));
        if (r < 0) throw Error(layout_.where + ": read failed: " + errno_text());
        if (r == 0)
            throw Error(layout_.where + ": the file ended while reading planes " + std::to_string(first) + ".." +
                        std::to_string(first + count - 1) + " (was it truncated after isokit started?)");
        done += std::size_t(r);
    }
    advise_after(first, count, {first, first + count});
    io::to_native(out, count * geometry_.dims[0] * geometry_.dims[1], type_size(geometry_.type()), layout_.endian);
    bytes_read_ += bytes;
}

// After planes [first, first + count) came in: read-ahead for as many planes after them, and, for a
// file that cannot stay cached until the next pass, the planes `behind` (no longer held) dropped
// from the page cache so that it does not push everything else out. A smaller file stays cached
// for the emit pass.
void PlaneSource::advise_after(std::size_t first, std::size_t count, ZRange behind) {
    const std::size_t pb = plane_bytes();
    if (drop_behind_ && behind.size() > 0)
        (void)::posix_fadvise(fd_, off_t(layout_.offset + behind.begin * pb), off_t(behind.size() * pb),
                              POSIX_FADV_DONTNEED);
    (void)::posix_fadvise(fd_, off_t(layout_.offset + (first + count) * pb), off_t(count * pb), POSIX_FADV_WILLNEED);
}

Volume PlaneSource::read(ZRange planes, Volume previous, ZRange held) {
    const std::size_t nz = geometry_.dims[2];
    if (planes.begin >= planes.end || planes.end > nz)
        throw Error(geometry_.source + ": planes " + std::to_string(planes.begin) + ".." + std::to_string(planes.end) +
                    " outside the volume's " + std::to_string(nz));
    Volume out = geometry_;
    out.dims[2] = planes.size();
    const std::size_t pb = plane_bytes();
    if (mapper_) {
        previous = Volume{};  // unmapped before the next planes come in
        if (std::shared_ptr<const void> mapped =
                mapper_->map(layout_.offset + std::uint64_t(planes.begin) * pb, planes.size() * pb)) {
            // Planes this slab shares with the one before were counted when they first came in.
            const std::size_t overlap =
                held.size() > 0 && held.begin <= planes.begin && held.end > planes.begin
                    ? std::min(held.end, planes.end) - planes.begin
                    : 0;
            const ZRange behind{held.begin, std::min(held.end, planes.begin)};
            advise_after(planes.begin, planes.size(), held.size() > 0 && behind.end > behind.begin ? behind : ZRange{});
            bytes_read_ += (planes.size() - overlap) * pb;
            Volume view = external_volume(geometry_.type(), mapped.get(), out.dims, mapped, geometry_.source);
            out.voxels = std::move(view.voxels);
            out.external = std::move(view.external);
            return out;
        }
    }
    std::size_t reuse_from = planes.end, reuse_to = planes.end;  // planes taken from `previous`
    // A buffer too small for the new planes is not grown: growing holds the old and the new buffer
    // at once (twice the planes at the peak); reading its few overlapping planes again costs less.
    const std::size_t capacity = std::visit([](const auto& v) { return v.capacity() * sizeof(v[0]); }, previous.voxels);
    if (held.size() > 0 && previous.dims[2] == held.size() && held.begin <= planes.begin && held.end > planes.begin &&
        capacity >= planes.size() * pb) {
        reuse_from = planes.begin;
        reuse_to = std::min(held.end, planes.end);
    }
    std::visit(
        [&](auto& vec) {
            using V = std::decay_t<decltype(vec)>;
            V data;
            if (reuse_to > reuse_from) {
                // Slide the overlap to the front of the old buffer, resized within its room: no second copy.
                data = std::move(std::get<V>(previous.voxels));
                const std::size_t plane = pb / sizeof(typename V::value_type);
                std::memmove(data.data(), data.data() + (reuse_from - held.begin) * plane,
                             (reuse_to - reuse_from) * pb);
                data.resize(planes.size() * plane);
            } else {
                previous = Volume{};  // freed before the new buffer is taken
                data.resize(planes.size() * (pb / sizeof(typename V::value_type)));
            }
            previous = Volume{};
            const std::size_t have = reuse_to > reuse_from ? reuse_to - reuse_from : 0;
            if (have < planes.size())
                read_planes(planes.begin + have, planes.size() - have,
                            reinterpret_cast<unsigned char*>(data.data()) + have * pb);
            vec = std::move(data);
        },
        out.voxels);
    return out;
}

}  // namespace isokit
