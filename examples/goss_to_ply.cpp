// goss_to_ply VOLUME ISO OUT.ply: reads a volume file (NRRD, MetaImage, NIfTI-1) or makes a built-in
// sample ("sample:torus:64x64x32"), extracts the iso-surface by marching cubes with normals from
// Goss's filter (7 taps, alpha 4) and writes a binary PLY. Prints the vertex and triangle counts
// and, for samples, the mean angle of the normals to the exact ones.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <isokit/error.hpp>
#include <isokit/export/mesh_io.hpp>
#include <isokit/gradient/filter.hpp>
#include <isokit/gradient/gradient_field.hpp>
#include <isokit/io/read_volume.hpp>
#include <isokit/metrics/angular_error.hpp>
#include <isokit/samples/sample.hpp>
#include <isokit/surface/marching_cubes.hpp>
#include <isokit/version.hpp>

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: goss_to_ply VOLUME ISO OUT.ply\n");
        return 2;
    }
    try {
        const std::string input = argv[1];
        const double iso = std::stod(argv[2]);
        isokit::Sample sample;
        if (isokit::is_sample_spec(input)) sample = isokit::make_sample(isokit::parse_sample_spec(input));
        else sample.volume = isokit::read_volume(input);

        isokit::FilterSpec goss;
        goss.kind = isokit::FilterKind::goss;  // taps 7, alpha 4: the defaults
        const isokit::GradientField field(sample.volume, isokit::make_filter(goss));
        const isokit::TriangleMesh mesh = isokit::marching_cubes(sample.volume, iso, field);
        isokit::write_mesh(argv[3], mesh);

        std::printf("isokit %s: %zu vertices, %zu triangles", isokit::version, mesh.vertex_count(),
                    mesh.triangle_count());
        if (sample.truth.gradient) {
            double sum = 0;
            for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
                const isokit::Vec3 g = sample.truth.gradient(isokit::to_double(mesh.positions[v]));
                sum += isokit::angle_degrees(isokit::to_double(mesh.normals[v]), {-g[0], -g[1], -g[2]});
            }
            std::printf(", mean error %.3f deg", mesh.vertex_count() ? sum / mesh.vertex_count() : 0.0);
        }
        std::printf("\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "goss_to_ply: %s\n", e.what());
        return 1;
    }
    return 0;
}
