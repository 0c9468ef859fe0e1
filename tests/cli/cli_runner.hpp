#pragma once
// Runs the isokit binary (ISOKIT_CLI) as a user would, with stdout and stderr captured to files
// (so neither is a terminal) and the exit code decoded.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace isokit::test {

struct RunResult {
    int code = -1;
    std::string out, err;
};

inline std::string read_text(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary);
    out << bytes;
}

// A fresh folder for one test's files, removed at the end of the test.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        static int counter = 0;
        path = std::filesystem::temp_directory_path() /
               ("isokit-test-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    std::string operator/(const std::string& name) const { return (path / name).string(); }
};

// `args` is passed through the shell: quote anything with spaces or % yourself.
inline RunResult run_cli(const std::string& args) {
    TempDir dir;
    const std::string out = dir / "stdout", err = dir / "stderr";
    const std::string command =
        std::string("'") + ISOKIT_CLI + "' " + args + " >'" + out + "' 2>'" + err + "' </dev/null";
    const int status = std::system(command.c_str());
    RunResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
}

// run_cli for a command that must succeed: its one JSON object on stdout (the command, its stdout
// and stderr are shown when it fails).
inline nlohmann::json run_cli_json(const std::string& args) {
    const RunResult r = run_cli(args);
    INFO(args << "\nstdout: " << r.out << "\nstderr: " << r.err);
    REQUIRE(r.code == 0);
    return nlohmann::json::parse(r.out);
}

inline std::string source_path(const std::string& relative) { return std::string(ISOKIT_SOURCE_DIR) + "/" + relative; }

}  // namespace isokit::test
