#pragma once
// Strict parsing of the words in text headers (NRRD, MetaImage). Every failure throws Error
// "<context>: <problem>", where context names the file and field ("brain.mha: field 'DimSize'").
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "isokit/volume.hpp"

namespace isokit::io {

std::string_view trim(std::string_view text);
std::vector<std::string_view> split_words(std::string_view text);
std::string lower(std::string_view text);

// "<path>: field '<name>'": the context every field error starts with.
std::string field_context(const std::string& path, std::string_view field);

// A whole number >= 0 (digits only, no sign, no fraction, no overflow of 64 bits).
std::uint64_t parse_count(std::string_view word, const std::string& context);
// A whole number with an optional sign.
std::int64_t parse_integer(std::string_view word, const std::string& context);
// A real number ("nan" and "inf" parse: callers check finiteness with the field's own message).
double parse_real(std::string_view word, const std::string& context);
// True/False, yes/no or 1/0, any case.
bool parse_bool(std::string_view word, const std::string& context);

// Exactly `count` whitespace-separated values.
std::vector<std::uint64_t> parse_counts(std::string_view text, std::size_t count, const std::string& context);
std::vector<double> parse_reals(std::string_view text, std::size_t count, const std::string& context);

// The dimension field of a volume header: 3, or 2 (an image reads as one slice).
int parse_dimension(std::string_view text, const std::string& context);
// The sizes field of a volume header of `dimension` axes as dims (1 for an absent third axis);
// refuses a size of 0.
void parse_sizes(std::string_view text, int dimension, const std::string& context, Dims& dims);

}  // namespace isokit::io
