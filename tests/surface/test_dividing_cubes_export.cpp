// Dividing-cubes points through the export module: PLY, glTF POINTS plain and meshopt-quantised.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "isokit/export/mesh_io.hpp"
#include "isokit/gradient/filter.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/metrics/angular_error.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/dividing_cubes.hpp"

using namespace isokit;

TEST_CASE("dividing cubes points export to PLY and glTF POINTS", "[surface][dividing][export]") {
    const Sample s = make_sample(parse_sample_spec("sample:sphere:32x32x32"));
    const GradientField field(s.volume, make_filter(FilterSpec{}));
    DividingCubesOptions o;
    o.spacing = 0.5;
    const PointCloud c = dividing_cubes(s.volume, s.iso, field, o);
    REQUIRE(c.size() > 1000);

    const auto dir = std::filesystem::temp_directory_path() / ("isokit_dc_export_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    for (const char* name : {"points.ply", "points.glb", "points.gltf"}) {
        INFO(name);
        const std::string path = (dir / name).string();
        write_points(path, c, {});
        const MeshFile f = read_mesh_file(path);
        CHECK(f.points);
        REQUIRE(f.mesh.positions.size() == c.size());
        CHECK(f.mesh.positions == c.positions);
        CHECK(f.mesh.normals == c.normals);
    }
    SECTION("meshopt + quantisation") {
        ExportOptions e;
        e.meshopt.enabled = true;
        const std::string path = (dir / "points_meshopt.glb").string();
        write_points(path, c, e);
        const PointCloud back = read_points(path);
        REQUIRE(back.size() == c.size());
        // 14-bit positions over a ~23-voxel box: within half a step (~0.0007) of the original.
        double worst = 0;
        for (std::size_t i = 0; i < c.size(); ++i)
            worst = std::max(worst, length(to_double(back.positions[i]) - to_double(c.positions[i])));
        CHECK(worst < 0.002);
        const AngularErrorStats a = summarize(angular_errors(back.normals, c.normals));
        CHECK(a.max < 0.5);  // 10-bit octahedral normals
        CHECK(std::filesystem::file_size(path) < std::filesystem::file_size(dir / "points.glb"));
    }
    std::filesystem::remove_all(dir);
}
