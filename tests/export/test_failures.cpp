// Failure modes of writing: size limit (disk full), unwritable or missing folder, devices,
// refused meshes and options. The previous file must survive every failure, and no temporary
// file may be left behind.
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include "../../libextract/src/export/geometry_view.hpp"
#include "isokit/error.hpp"
#include "isokit/export/mesh_io.hpp"
#include "test_meshes.hpp"

using namespace isokit;
using namespace isokit::test;

namespace {

// Runs a write in a child whose file-size limit is `limit` bytes (like `ulimit -f`), with SIGXFSZ
// ignored so the limit shows up as EFBIG. Child exit codes: 0 the expected Error naming `path`,
// 1 no error, 2 an Error without the path, 3 another exception.
int write_under_limit(const std::string& path, const std::string& named, rlim_t limit, const ExportOptions& o,
                      const TriangleMesh& m) {
    const pid_t pid = fork();
    if (pid == 0) {
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit rl{limit, limit};
        setrlimit(RLIMIT_FSIZE, &rl);
        try {
            write_mesh(path, m, o);
            _exit(1);
        } catch (const Error& e) {
            _exit(std::string(e.what()).find(named) != std::string::npos ? 0 : 2);
        } catch (...) {
            _exit(3);
        }
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

}  // namespace

TEST_CASE("A file-size limit (disk full) leaves the previous file intact and no temporary", "[failure]") {
    const TriangleMesh big = icosphere(5);  // ~0.5 MB as PLY, far above the limit
    for (const char* name : {"out.ply", "out.glb", "out.obj"}) {
        INFO(name);
        const std::string dir = scratch(std::string("fsize_") + name);
        const std::string path = dir + "/" + name;
        write_mesh(path, icosphere(0));
        const std::string before = slurp(path);
        REQUIRE(before.size() < 8192);
        CHECK(write_under_limit(path, path, 16384, {}, big) == 0);
        CHECK(slurp(path) == before);
        CHECK(files_in(dir) == 1);
    }
}

TEST_CASE("A .gltf and its .bin are committed together or not at all", "[failure]") {
    const std::string dir = scratch("fsize_gltf");
    const std::string path = dir + "/m.gltf";
    write_mesh(path, icosphere(0));
    const std::string gltf = slurp(path), bin = slurp(dir + "/m.bin");
    // The .bin outgrows the limit: neither file may change.
    CHECK(write_under_limit(path, "m.bin", 16384, {}, icosphere(5)) == 0);
    CHECK(slurp(path) == gltf);
    CHECK(slurp(dir + "/m.bin") == bin);
    CHECK(files_in(dir) == 2);
}

TEST_CASE("Missing or unwritable folders are reported with the path", "[failure]") {
    const std::string dir = scratch("folders");
    const TriangleMesh m = icosphere(1);
    CHECK_THROWS_WITH(write_mesh(dir + "/no/such/folder/m.ply", m), Catch::Contains(dir + "/no/such/folder/m.ply"));
    spit(dir + "/file", "x");
    CHECK_THROWS_WITH(write_mesh(dir + "/file/m.glb", m), Catch::Contains("file/m.glb"));
    // procfs refuses new files even for root (a chmod 0555 folder would not stop root).
    CHECK_THROWS_WITH(write_mesh("/proc/isokit-test.ply", m), Catch::Contains("/proc/isokit-test.ply"));
    // A folder as the target is not renamed over.
    std::filesystem::create_directory(dir + "/sub.ply");
    CHECK_THROWS_WITH(write_mesh(dir + "/sub.ply", m), Catch::Contains("not a regular file"));
    CHECK(std::filesystem::is_directory(dir + "/sub.ply"));
}

TEST_CASE("/dev/null is written directly, in every format", "[failure]") {
    const TriangleMesh m = icosphere(2);
    for (ExportFormat f : {ExportFormat::ply, ExportFormat::gltf, ExportFormat::glb, ExportFormat::obj}) {
        ExportOptions o;
        o.format = f;
        CHECK_NOTHROW(write_mesh("/dev/null", m, o));
    }
    ExportOptions o;
    o.format = ExportFormat::glb;
    o.draco.enabled = true;
    CHECK_NOTHROW(write_mesh("/dev/null", m, o));
    struct stat st {};
    REQUIRE(stat("/dev/null", &st) == 0);
    CHECK(S_ISCHR(st.st_mode));
    CHECK_FALSE(std::filesystem::exists("/dev/null.bin"));
    // Without an extension or a format there is no telling what to write.
    CHECK_THROWS_WITH(write_mesh("/dev/null", m), Catch::Contains("format"));
}

TEST_CASE("Meshes that a format cannot hold are refused, not corrupted", "[failure]") {
    const std::string dir = scratch("refused");
    CHECK_THROWS_WITH(check_vertex_limit("x.ply", 0x100000000ull), Catch::Contains("u32"));
    CHECK_NOTHROW(check_vertex_limit("x.ply", 0xFFFFFFFFull));
    CHECK_THROWS_WITH(check_glb_size("x.glb", 0x80000000ull), Catch::Contains("2 GiB"));
    CHECK_NOTHROW(check_glb_size("x.glb", 0x7FFFFFFFull));

    TriangleMesh m = icosphere(1);
    m.indices.back() = 4000;
    CHECK_THROWS_WITH(write_mesh(dir + "/m.ply", m), Catch::Contains("index"));
    m = icosphere(1);
    m.indices.pop_back();
    CHECK_THROWS_WITH(write_mesh(dir + "/m.glb", m), Catch::Contains("triangles"));
    m = icosphere(1);
    m.normals.pop_back();
    CHECK_THROWS_WITH(write_mesh(dir + "/m.glb", m), Catch::Contains("normals"));
    m = icosphere(1);
    m.positions[3][1] = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_WITH(write_mesh(dir + "/m.ply", m), Catch::Contains("non-finite"));
    m = icosphere(1);
    m.normals[2] = {0, 0, 0};
    CHECK_THROWS_WITH(write_mesh(dir + "/m.glb", m), Catch::Contains("zero normal"));
    CHECK(files_in(dir) == 0);
}

TEST_CASE("Options that do not fit the format are refused with the option named", "[failure]") {
    // In library terms (the CLI adds its flag names).
    const std::string dir = scratch("options");
    const TriangleMesh m = icosphere(1);
    ExportOptions o;
    o.draco.enabled = true;
    CHECK_THROWS_WITH(write_mesh(dir + "/m.ply", m, o), Catch::Contains("Draco compression needs a .gltf or .glb"));
    CHECK_THROWS_WITH(write_points(dir + "/p.glb", sphere_points(1), o),
                      Catch::Contains("use meshopt for point clouds"));
    o.meshopt.enabled = true;
    CHECK_THROWS_WITH(write_mesh(dir + "/m.glb", m, o), Catch::Contains("one of"));
    o = {};
    o.ascii = true;
    CHECK_THROWS_WITH(write_mesh(dir + "/m.glb", m, o), Catch::Contains("ASCII output applies to PLY only"));
    o = {};
    o.draco.enabled = true;
    o.draco.normal_bits = 40;
    CHECK_THROWS_WITH(write_mesh(dir + "/m.glb", m, o), Catch::Contains("Draco normal bits"));
    CHECK_THROWS_WITH(write_mesh(dir + "/m.stl", m), Catch::Contains(".stl"));
    CHECK(files_in(dir) == 0);
}
