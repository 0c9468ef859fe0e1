#pragma once
// z-planes of a volume file read on demand, for extraction out of core. The header is parsed by the
// volume readers (read_volume with ReadOptions::layout), so every format and every header check is
// theirs; only the voxels are read here, plane by plane. Voxels in native byte order, aligned for
// their type, on a local filesystem are mapped read-only a slab at a time, as the in-core reader
// maps the whole file (no copy, no zero-fill: streaming then costs about what in core does); the
// rest is read with pread. Both use posix_fadvise (read-ahead for the planes to come; pages dropped
// behind when the file exceeds half the memory, else kept for the second pass). gzip data are
// inflated once, streaming, into a temporary raw file (in TMPDIR, removed with the source) and
// read from there.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "isokit/io/read_volume.hpp"
#include "isokit/surface/marching_cubes_slab.hpp"
#include "isokit/volume.hpp"

namespace isokit {

namespace io {
class InputFile;
}

class PlaneSource {
public:
    // Reads the header of `path` (read_volume's formats; `raw` given: a headerless raw file).
    // Throws Error as the readers do, and for text-encoded voxels.
    explicit PlaneSource(const std::string& path, const std::optional<RawOptions>& raw = std::nullopt);
    ~PlaneSource();
    PlaneSource(const PlaneSource&) = delete;
    PlaneSource& operator=(const PlaneSource&) = delete;

    // dims, type, spacing, origin, directions, space, unit, value map and source; no voxels.
    const Volume& geometry() const { return geometry_; }
    std::size_t plane_bytes() const { return geometry_.dims[0] * geometry_.dims[1] * type_size(geometry_.type()); }

    // Planes [planes.begin, planes.end) as a volume of that many planes with the whole volume's
    // geometry (as GradientField's planes constructor wants it), native byte order. `previous` is
    // released first (so one slab's planes are held at a time); a mapped source maps the planes,
    // a read one reuses the planes `previous` holds (planes only move up in a sweep) when its buffer
    // has room, and reads the rest.
    Volume read(ZRange planes, Volume previous = {}, ZRange held = {});

    // Voxel bytes taken from the file so far. A plane a slab shares with the one before counts once
    // when it is mapped or kept in the buffer, twice when the buffer had no room and it was read again.
    std::size_t bytes_read() const { return bytes_read_; }

private:
    void read_planes(std::size_t first, std::size_t count, void* out);
    void advise_after(std::size_t first, std::size_t count, ZRange behind);

    Volume geometry_;
    VoxelLayout layout_;
    int fd_ = -1;
    std::unique_ptr<io::InputFile> mapper_;  // set when the voxels can be mapped
    std::string temp_;  // the inflated copy of gzip data, removed by the destructor
    std::size_t bytes_read_ = 0;
    bool drop_behind_ = false;  // the voxels exceed half the machine's memory
};

}  // namespace isokit
