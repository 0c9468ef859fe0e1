// Picks the reader for a path: by extension first, then by the first bytes of the file.
#include <cstring>

#include "gzip_inflate.hpp"
#include "input_file.hpp"
#include "isokit/error.hpp"
#include "isokit/io/read_volume.hpp"
#include "text_fields.hpp"

namespace isokit {

namespace {

enum class Format { nrrd, metaimage, nifti, unknown };

bool ends_with(const std::string& s, const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

Format by_extension(const std::string& path) {
    const std::string p = io::lower(path);
    if (ends_with(p, ".nrrd") || ends_with(p, ".nhdr")) return Format::nrrd;
    if (ends_with(p, ".mha") || ends_with(p, ".mhd")) return Format::metaimage;
    for (const char* ext : {".nii", ".nii.gz", ".hdr", ".hdr.gz", ".img", ".img.gz"})
        if (ends_with(p, ext)) return Format::nifti;
    return Format::unknown;
}

Format by_content(const std::string& path) {
    io::InputFile file(path);
    unsigned char head[352] = {};
    const std::size_t got = file.read_some(head, sizeof head);
    if (got >= 4 && std::memcmp(head, "NRRD", 4) == 0) return Format::nrrd;
    if (io::starts_with_gzip_magic(file)) return Format::nifti;  // the one gzip-wrapped format read here
    // "n+1": a single-file NIfTI-1; "ni1": the header of a .hdr/.img pair.
    if (got >= 348 && (std::memcmp(head + 344, "n+1", 4) == 0 || std::memcmp(head + 344, "ni1", 4) == 0))
        return Format::nifti;
    const std::string text(reinterpret_cast<const char*>(head), got);
    for (const char* key : {"ObjectType", "NDims"})
        if (text.rfind(key, 0) == 0) return Format::metaimage;
    return Format::unknown;
}

}  // namespace

Volume read_volume(const std::string& path, const std::optional<RawOptions>& raw, const ReadOptions& options) {
    if (raw) return read_raw(path, *raw, options);
    Format format = by_extension(path);
    if (format == Format::unknown) format = by_content(path);
    switch (format) {
        case Format::nrrd:
            return read_nrrd(path, options);
        case Format::metaimage:
            return read_metaimage(path, options);
        case Format::nifti:
            return read_nifti(path, options);
        case Format::unknown:
            break;
    }
    throw Error(path +
                ": unknown volume format (expected .nrrd, .nhdr, .mha, .mhd, .nii, .nii.gz or a NIfTI "
                ".hdr/.img pair; a headerless "
                "raw file needs its dims and type given)");
}

}  // namespace isokit
