#include "read_whole_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "isokit/error.hpp"

namespace isokit {

std::vector<char> read_whole_file(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) throw Error(path + ": cannot read: " + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) throw Error(path + ": is a folder, not a file");
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!f) throw Error(path + ": cannot open: " + std::strerror(errno));
    std::vector<char> data;
    // Read in blocks rather than trusting st_size, so FIFOs and growing files also work; the size
    // of a regular file only saves the reallocations.
    if (S_ISREG(st.st_mode) && st.st_size > 0) data.reserve(static_cast<std::size_t>(st.st_size));
    char block[1 << 16];
    for (;;) {
        const std::size_t n = std::fread(block, 1, sizeof block, f.get());
        data.insert(data.end(), block, block + n);
        if (n < sizeof block) break;
    }
    if (std::ferror(f.get())) throw Error(path + ": read failed: " + std::strerror(errno));
    return data;
}

}  // namespace isokit
