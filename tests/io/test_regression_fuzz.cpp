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
    for (const auto& p : regressions("metaimage"))
        read_or_refuse(p, [](const std::string& f) { return isokit::read_metaimage(f); });
}

TEST_CASE("fuzz regressions: NIfTI reader and content sniffing", "[regression]") {
    for (const auto& p : regressions("nifti")) {
        read_or_refuse(p, [](const std::string& f) { return isokit::read_nifti(f); });
        read_or_refuse(p, [](const std::string& f) { return isokit::read_volume(f); });
    }
}
