// The VOLUME sample-spec parser ("sample:NAME[:NXxNYxNZ][:TYPE]") and the voxel type names. A spec
// that parses with a small explicit size is also built, and its volume checked (no NaN/Inf, dims
// as asked): the parser must never hand make_sample something it then mishandles.
#include "harness_support.hpp"
#include "isokit/samples/sample.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace isokit;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        (void)parse_voxel_type(text, "--type");
    } catch (const Error&) {}
    SampleSpec spec;
    try {
        spec = parse_sample_spec(text);
    } catch (const Error& e) {
        // The message quotes the text, so a text starting with NUL reads as empty through what().
        if (std::string_view(e.what()).empty() && (text.empty() || text[0] != '\0')) fuzz::fail("empty error message");
        return 0;
    }
    if (!is_sample_spec(text)) fuzz::fail("parse_sample_spec accepted text that is_sample_spec rejects");
    const Dims d = spec.dims;
    if (d[0] == 0 || d[1] == 0 || d[2] == 0 || d[0] > 16 || d[1] > 16 || d[2] > 16) return 0;
    spec.max_bytes = fuzz::max_bytes;
    try {
        const Sample s = make_sample(spec);
        if (s.volume.dims != d) fuzz::fail("sample dims differ from the spec");
        fuzz::check_volume(s.volume);
        check_finite(s.volume);
    } catch (const Error&) {
        // a size the sample cannot use (e.g. too small for the torus) is refused: fine
    }
    return 0;
}
