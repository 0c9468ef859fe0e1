// NIfTI-1 reader, plain and gzip-compressed (the reader detects the gzip magic, so the corpus holds
// both .nii and .nii.gz bytes). Also runs the content sniffing of read_volume on the same bytes
// under a name without a known extension.
#include "harness_support.hpp"
#include "isokit/io/read_volume.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace isokit;
    const ReadOptions options{fuzz::max_bytes};
    const std::string path = fuzz::scratch().write("input.nii", data, size);
    fuzz::read_and_check([&] { return read_nifti(path, options); });
    const std::string sniffed = fuzz::scratch().write("input.vol", data, size);
    fuzz::read_and_check([&] { return read_volume(sniffed, std::nullopt, options); });
    return 0;
}
