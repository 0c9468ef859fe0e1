// Writes the volumes of the streaming tests into a folder (never into the source tree):
//   blobs.nrrd    301 x 257 x 263 u16, three Gaussian blobs well inside (a closed surface at 8000),
//                 hashed noise, anisotropic spacing and a mirrored x axis (negative determinant);
//   waves.raw     64 x 64 x 1000 f32 headerless, sums of sines (open surfaces through every face);
//   grains.nrrd   97 x 83 x 71 u8 gzip, random binary voxels (tunnels, interior vertices and
//                 vanishing gradients in every slab).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "isokit/io/read_volume.hpp"
#include "isokit/volume.hpp"

namespace {

std::uint32_t hash(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: stream_fixtures DIR\n");
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    using isokit::Volume;
    using isokit::VoxelType;
    {
        Volume v = isokit::make_volume({301, 257, 263}, VoxelType::u16);
        v.spacing = {0.8, 0.9, 1.3};
        v.origin = {-12.5, 3.0, 40.25};
        v.directions = isokit::Mat3{{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
        auto& d = std::get<std::vector<std::uint16_t>>(v.voxels);
        const double c[3][4] = {{110, 120, 100, 38}, {190, 140, 160, 45}, {150, 100, 200, 30}};
        for (std::size_t k = 0; k < 263; ++k)
            for (std::size_t j = 0; j < 257; ++j)
                for (std::size_t i = 0; i < 301; ++i) {
                    double f = 1000;
                    for (const auto& b : c) {
                        const double r2 = (i - b[0]) * (i - b[0]) + (j - b[1]) * (j - b[1]) + (k - b[2]) * (k - b[2]);
                        f += 20000 * std::exp(-r2 / (2 * b[3] * b[3]));
                    }
                    const std::size_t at = v.index(i, j, k);
                    f += double(hash(std::uint32_t(at)) % 601) - 300.0;
                    d[at] = std::uint16_t(std::lround(std::clamp(f, 0.0, 65535.0)));
                }
        isokit::write_nrrd(v, (dir / "blobs.nrrd").string());
    }
    {
        std::FILE* f = std::fopen((dir / "waves.raw").string().c_str(), "wb");
        if (!f) return 1;
        for (std::size_t k = 0; k < 1000; ++k)
            for (std::size_t j = 0; j < 64; ++j)
                for (std::size_t i = 0; i < 64; ++i) {
                    const float v = float(std::sin(0.21 * i + 0.3) + std::sin(0.17 * j) + std::sin(0.05 * k) +
                                          0.3 * std::sin(0.11 * double(i + j + k)));
                    std::fwrite(&v, sizeof v, 1, f);
                }
        if (std::fclose(f) != 0) return 1;
    }
    {
        Volume v = isokit::make_volume({97, 83, 71}, VoxelType::u8);
        auto& d = std::get<std::vector<std::uint8_t>>(v.voxels);
        for (std::size_t q = 0; q < d.size(); ++q) d[q] = hash(std::uint32_t(q) * 2654435761U) % 100 < 45 ? 255 : 0;
        isokit::write_nrrd(v, (dir / "grains.nrrd").string(), true);
    }
    return 0;
}
