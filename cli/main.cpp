// The isokit command: wires readers, gradient filters, extraction and export together; it holds no
// algorithm. Exit codes: 0 success, 1 bad data or failure (isokit::Error or anything else), 2 bad
// usage (CLI11's message). It never lets an exception escape.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <csignal>

#include <cstdio>
#include <exception>
#include <iostream>
#include <iterator>
#include <new>
#include <string_view>
#include <utility>

#include "commands.hpp"
#include "isokit/error.hpp"
#include "isokit/version.hpp"

namespace {

int fail(const char* message) {
    std::cout.flush();
    std::cerr << "isokit: error: " << message << '\n';
    return 1;
}

// Volume files are memory-mapped (isokit::ReadOptions::map). The readers check the size once the
// pages are in, but a file truncated by another program later still loses its pages, and touching
// one raises SIGBUS. That is reported as an error like any other bad input: a message and exit 1,
// no output renamed into place (an unfinished temporary file may remain beside it).
void on_lost_mapping(int) {
    static const char message[] =
        "isokit: error: an input file shrank or became unreadable while isokit was using it (another program "
        "truncated or replaced it); no output was completed\n";
    [[maybe_unused]] const auto n = ::write(STDERR_FILENO, message, sizeof message - 1);
    ::_exit(1);
}

int run(int argc, char** argv) {
    struct sigaction bus {};
    bus.sa_handler = on_lost_mapping;
    ::sigaction(SIGBUS, &bus, nullptr);
    using namespace isokit::cli;
    CLI::App app{"isokit: iso-surfaces from volume data, with normals from Goss's adjustable gradient filter",
                 "isokit"};
    app.set_version_flag("--version", isokit::version);
    app.require_subcommand(1);

    // One line per subcommand (see commands.hpp), in --help's order. A command line that names one
    // gets only that one: building every subcommand's options (CLI11 allocates a few thousand
    // strings) was ~1.7 ms of each run's start-up (issue 16). Anything else (--help, --version, a
    // misspelt or missing subcommand) gets them all, so help and errors list every command.
    using Register = void (*)(CLI::App&);
    static constexpr std::pair<std::string_view, Register> commands[] = {
        {"info", register_info},     {"filter", register_filter}, {"extract", register_extract},
        {"points", register_points}, {"render", register_render}, {"compare", register_compare},
        {"bench", register_bench},   {"bake", register_bake},     {"plan", register_plan},
        {"merge", register_merge}};
    const std::string_view named = argc > 1 ? argv[1] : "";
    const bool known =
        std::any_of(std::begin(commands), std::end(commands), [&](const auto& c) { return c.first == named; });
    for (const auto& [name, add] : commands)
        if (!known || name == named) add(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::RuntimeError& e) {
        // Thrown by a command that has already reported its failure and only sets the exit code.
        return e.get_exit_code();
    } catch (const CLI::ParseError& e) {
        // Help and --version exit 0; every other parse or validation error is bad usage.
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const isokit::Error& e) {
        return fail(e.what());
    } catch (const std::bad_alloc&) {
        return fail("out of memory (try a smaller volume or --max-memory to be told before allocating)");
    } catch (const std::exception& e) {
        return fail(e.what());
    } catch (...) {
        return fail("unexpected failure");
    }
}
