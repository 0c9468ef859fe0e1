// extract/points --mpi in isokit: this rank becomes isokit-mpi, the same command linked with the MPI
// driver, built and installed beside it. Linking OpenMPI (libmpi, open-rte, open-pal, hwloc, libevent)
// into isokit cost every command ~2 ms of start-up and ~1 MiB resident (issue 16), though only the
// ranks of an mpirun job use it. exec keeps the process (pid, environment, the descriptors mpirun's
// launcher set up), so to mpirun it is the same rank; its arguments are this process's own, as the
// kernel kept them, so isokit-mpi parses exactly what isokit did.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "isokit/error.hpp"
#include "stream_cli.hpp"

namespace isokit::cli {

namespace {

std::string own_path() {
    std::vector<char> buf(4096);
    const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
    if (n <= 0) throw Error(std::string("--mpi: cannot find the isokit program's own path: ") + std::strerror(errno));
    return std::string(buf.data(), static_cast<std::size_t>(n));
}

std::vector<std::string> own_arguments() {
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::string> args;
    for (std::size_t at = 0; at < all.size();) {
        const std::size_t end = all.find('\0', at);
        args.push_back(all.substr(at, end - at));
        if (end == std::string::npos) break;
        at = end + 1;
    }
    if (args.empty()) throw Error("--mpi: cannot read the command line from /proc/self/cmdline");
    return args;
}

}  // namespace

void run_mpi_extract(const StreamExtractRequest&) {
    const std::string self = own_path();
    const std::string driver = self.substr(0, self.rfind('/') + 1) + "isokit-mpi";
    std::vector<std::string> args = own_arguments();
    args[0] = driver;
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::cout.flush();
    ::execv(driver.c_str(), argv.data());
    throw Error("--mpi: cannot run " + driver + " (" + std::strerror(errno) +
                "); the MPI driver is a program of its own, built and installed beside isokit");
}

}  // namespace isokit::cli
