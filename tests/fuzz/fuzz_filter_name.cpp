// The compact filter-name parser ("central", "goss:4:9", ...). A name that parses is built, and its
// canonical name must parse back to the same canonical name; every tap must be finite.
#include <cmath>

#include "harness_support.hpp"
#include "isokit/gradient/filter.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace isokit;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    FilterSpec spec;
    try {
        spec = parse_filter(text);
    } catch (const Error& e) {
        // The message quotes the text, so a text starting with NUL reads as empty through what().
        if (std::string_view(e.what()).empty() && (text.empty() || text[0] != '\0')) fuzz::fail("empty error message");
        return 0;
    }
    const std::string name = filter_name(spec);
    try {
        if (filter_name(parse_filter(name)) != name) fuzz::fail("canonical name '" + name + "' does not round-trip");
    } catch (const Error& e) {
        fuzz::fail("canonical name '" + name + "' does not parse: " + e.what());
    }
    try {
        const GradientFilter f = make_filter(spec);
        for (double t : f.derivative.taps)
            if (!std::isfinite(t)) fuzz::fail("non-finite tap in " + name);
        for (double t : f.smoothing.taps)
            if (!std::isfinite(t)) fuzz::fail("non-finite smoothing tap in " + name);
    } catch (const Error&) {
        // parameters out of range (taps > 257, ...) are refused by make_filter: fine
    }
    return 0;
}
