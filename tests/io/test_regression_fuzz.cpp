// Inputs that once crashed a fuzz harness (tests/fuzz), saved in tests/data/regressions/ as
// <harness>-<what>. Each must now be read or refused with an isokit::Error naming the file; any
// other exception (std::out_of_range, ...) or a crash fails. tests/fuzz/run_fuzzers.sh also
// replays them through the harnesses under ASan/UBSan.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "isokit/io/read_volume.hpp"

namespace {

namespace fs = std::filesystem;

// The saved inputs whose name starts with `harness` + "-".
std::vector<std::string> regressions(const std::string& harness) {
    std::vector<std::string> paths;
    const fs::path dir = fs::path(ISOKIT_SOURCE_DIR) / "tests/data/regressions";
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind(harness + "-", 0) == 0) paths.push_back(e.path().string());
    std::sort(paths.begin(), paths.end());
    return paths;
}

template <class Read>
void read_or_refuse(const std::string& path, Read&& read) {
    INFO(path);
    try {
        const isokit::Volume v = read(path);
        CHECK(v.voxel_count() >= 1);
    } catch (const isokit::Error& e) {
        CHECK(std::string(e.what()).find(fs::path(path).filename().string()) != std::string::npos);
    }
}

}  // namespace

TEST_CASE("fuzz regressions: NRRD reader", "[regression]") {
    const auto paths = regressions("nrrd");
    CHECK_FALSE(paths.empty());
    for (const auto& p : paths) read_or_refuse(p, [](const std::string& f) { return isokit::read_nrrd(f); });
}

TEST_CASE("fuzz regressions: MetaImage reader", "[regression]") {
    const auto paths = regressions("metaimage");
    CHECK_FALSE(paths.empty());
    for (const auto& p : paths) read_or_refuse(p, [](const std::string& f) { return isokit::read_metaimage(f); });
}

// No NIfTI input has ever been saved (fuzz_nifti has found nothing, RELIABILITY.md), so a NIfTI case
// of its own would loop over nothing. Instead every saved input must name a known harness: a future
// nifti-* input is then replayed here through read_nifti and read_volume's content sniffing, and a
// misnamed file, which nothing would replay, fails.
TEST_CASE("fuzz regressions: every saved input names a harness that replays it", "[regression]") {
    for (const auto& e : fs::directory_iterator(fs::path(ISOKIT_SOURCE_DIR) / "tests/data/regressions")) {
        const std::string name = e.path().filename().string();
        const std::string harness = name.substr(0, name.find('-'));
        INFO(name);
        if (harness == "nifti") {
            read_or_refuse(e.path().string(), [](const std::string& f) { return isokit::read_nifti(f); });
            read_or_refuse(e.path().string(), [](const std::string& f) { return isokit::read_volume(f); });
        } else {
            // nrrd, metaimage: the cases above; mesh readers: tests/fuzz/run_fuzzers.sh and the unit
            // cases in tests/export.
            CHECK((harness == "nrrd" || harness == "metaimage" || harness == "gltf" || harness == "ply"));
        }
    }
}
