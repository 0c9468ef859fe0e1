// NRRD writer: an attached-header NRRD0004 that teem, ITK and 3D Slicer read, and read_nrrd gives
// back byte-exact. Geometry goes in `space directions` / `space origin` (the volume's own space,
// LPS when it names none) because those tools ignore `spacings` once a space is set.
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "byte_swap.hpp"
#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"
#include "isokit/io/read_volume.hpp"
#include "nrrd_type.hpp"

namespace isokit {

namespace {

// Shortest text that reads back to the same double.
std::string exact(double x) {
    char buffer[32];
    for (int digits = 15; digits <= 17; ++digits) {
        std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
        if (std::strtod(buffer, nullptr) == x) break;
    }
    return buffer;
}

// NRRD's name of Volume::space; volumes without one are written in LPS, as ITK and Slicer assume.
std::string nrrd_space(const std::string& space) {
    if (space == "RAS") return "right-anterior-superior";
    if (space == "scanner-xyz" || space == "3D-right-handed" || space == "3D-left-handed") return space;
    return "left-posterior-superior";
}

// "(x,y,z)" of one axis' step: its direction times its spacing.
std::string step_vector(const Volume& v, int axis) {
    std::string out = "(";
    for (int w = 0; w < 3; ++w) {
        if (w) out += ',';
        out += exact(v.directions[w][axis] * v.spacing[axis]);
    }
    out += ')';
    return out;
}

std::string nrrd_header(const Volume& v, bool gzip) {
    const Vec3& o = v.origin;
    std::string h = "NRRD0004\n";
    h += "# Complete NRRD file format specification at: http://teem.sourceforge.net/nrrd/format.html\n";
    h += "# written by isokit\n";
    h += "type: " + std::string(io::nrrd_type_name(v.type())) + "\n";
    h += "dimension: 3\n";
    h += "space: " + nrrd_space(v.space) + "\n";
    h += "sizes: " + std::to_string(v.dims[0]) + " " + std::to_string(v.dims[1]) + " " + std::to_string(v.dims[2]) +
         "\n";
    h += "space directions: " + step_vector(v, 0) + " " + step_vector(v, 1) + " " + step_vector(v, 2) + "\n";
    h += "kinds: domain domain domain\n";
    h += "endian: little\n";
    h += std::string("encoding: ") + (gzip ? "gzip" : "raw") + "\n";
    h += "space origin: (" + exact(o[0]) + "," + exact(o[1]) + "," + exact(o[2]) + ")\n";
    if (!v.unit.empty()) h += "space units: \"" + v.unit + "\" \"" + v.unit + "\" \"" + v.unit + "\"\n";
    if (v.scale != 1.0) h += "isokit_value_scale:=" + exact(v.scale) + "\n";
    if (v.offset != 0.0) h += "isokit_value_offset:=" + exact(v.offset) + "\n";
    return h + "\n";
}

// Hands the voxels out in little-endian chunks, swapping a copy on big-endian hosts only.
template <class Sink>
void little_endian_chunks(const Volume& v, Sink&& sink) {
    const auto* bytes = static_cast<const unsigned char*>(v.data());
    const std::size_t total = v.byte_size();
    const std::size_t element = type_size(v.type());
    if (io::native_endian() == Endian::little) {
        sink(bytes, total);
        return;
    }
    std::vector<unsigned char> chunk;
    const std::size_t step = (std::size_t{1} << 20) / element * element;
    for (std::size_t at = 0; at < total; at += step) {
        const std::size_t n = std::min(step, total - at);
        chunk.assign(bytes + at, bytes + at + n);
        io::swap_bytes(chunk.data(), n / element, element);
        sink(chunk.data(), n);
    }
}

void write_gzip(AtomicFile& out, const Volume& v) {
    z_stream z{};
    // 15 + 16: a gzip wrapper, which NRRD's "gzip" encoding means.
    if (deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        throw Error(out.path() + ": cannot start zlib");
    std::vector<unsigned char> buffer(1 << 18);
    auto pump = [&](int flush) {
        int ret;
        do {
            z.next_out = buffer.data();
            z.avail_out = static_cast<uInt>(buffer.size());
            ret = deflate(&z, flush);
            if (ret == Z_STREAM_ERROR) {
                deflateEnd(&z);
                throw Error(out.path() + ": gzip compression failed");
            }
            try {
                out.write(buffer.data(), buffer.size() - z.avail_out);
            } catch (...) {
                deflateEnd(&z);
                throw;
            }
        } while (z.avail_out == 0 || (flush == Z_FINISH && ret != Z_STREAM_END));
    };
    little_endian_chunks(v, [&](const unsigned char* p, std::size_t n) {
        while (n > 0) {
            const std::size_t chunk = std::min<std::size_t>(n, 1u << 30);
            z.next_in = const_cast<unsigned char*>(p);
            z.avail_in = static_cast<uInt>(chunk);
            pump(Z_NO_FLUSH);
            p += chunk;
            n -= chunk;
        }
    });
    pump(Z_FINISH);
    deflateEnd(&z);
}

}  // namespace

void write_nrrd(const Volume& volume, const std::string& path, bool gzip) {
    validate_geometry(volume.dims, volume.spacing, path + ": volume to write");
    // A volume over external memory (a mapped file, numpy) holds its voxels there, not in `voxels`.
    const std::size_t stored =
        volume.external ? volume.voxel_count() : std::visit([](const auto& vec) { return vec.size(); }, volume.voxels);
    if (stored != volume.voxel_count())
        throw Error(path + ": volume to write holds " + std::to_string(stored) + " voxels, its dims say " +
                    std::to_string(volume.voxel_count()));
    for (double x : {volume.origin[0], volume.origin[1], volume.origin[2], volume.scale, volume.offset})
        if (!std::isfinite(x)) throw Error(path + ": volume to write has a non-finite origin, scale or offset");
    for (const auto& row : volume.directions)
        for (double x : row)
            if (!std::isfinite(x)) throw Error(path + ": volume to write has non-finite directions");
    if (!(std::abs(determinant(volume.directions)) >= 1e-3))
        throw Error(path + ": volume to write has degenerate directions (their determinant is about 0)");
    if (volume.unit.find('"') != std::string::npos)
        throw Error(path + ": volume to write has a unit with a quote in it");

    AtomicFile out(path);
    out.write(nrrd_header(volume, gzip));
    if (gzip) write_gzip(out, volume);
    else little_endian_chunks(volume, [&](const unsigned char* p, std::size_t n) { out.write(p, n); });
    out.commit();
}

}  // namespace isokit
