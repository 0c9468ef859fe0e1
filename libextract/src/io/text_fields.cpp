#include "text_fields.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "isokit/error.hpp"

namespace isokit::io {

namespace {
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::string quoted(std::string_view word) {
    // Keep messages one readable line even when a header holds binary junk.
    std::string q = "'";
    for (char c : word.substr(0, 60)) q += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
    if (word.size() > 60) q += "...";
    return q + "'";
}

void check_count(std::size_t found, std::size_t expected, const std::string& context) {
    if (found != expected)
        throw Error(context + ": expected " + std::to_string(expected) + " value" + (expected == 1 ? "" : "s") +
                    ", found " + std::to_string(found));
}
}  // namespace

std::string_view trim(std::string_view text) {
    while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
    while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
    return text;
}

std::vector<std::string_view> split_words(std::string_view text) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && is_space(text[i])) ++i;
        const std::size_t start = i;
        while (i < text.size() && !is_space(text[i])) ++i;
        if (i > start) words.push_back(text.substr(start, i - start));
    }
    return words;
}

std::string lower(std::string_view text) {
    std::string s(text);
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

std::string field_context(const std::string& path, std::string_view field) {
    return path + ": field '" + std::string(field) + "'";
}

std::uint64_t parse_count(std::string_view word, const std::string& context) {
    std::uint64_t value = 0;
    const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (ec == std::errc::result_out_of_range) throw Error(context + ": " + quoted(word) + " is too large");
    if (word.empty() || word.front() == '-' || ec != std::errc() || end != word.data() + word.size())
        throw Error(context + ": " + quoted(word) + " is not a whole number >= 0");
    return value;
}

std::int64_t parse_integer(std::string_view word, const std::string& context) {
    std::string_view digits = word;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    std::int64_t value = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (ec == std::errc::result_out_of_range) throw Error(context + ": " + quoted(word) + " is out of range");
    if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size())
        throw Error(context + ": " + quoted(word) + " is not a whole number");
    return value;
}

double parse_real(std::string_view word, const std::string& context) {
    std::string_view digits = word;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    double value = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (digits.empty() || ec == std::errc::invalid_argument || end != digits.data() + digits.size())
        throw Error(context + ": " + quoted(word) + " is not a number");
    if (ec == std::errc::result_out_of_range) throw Error(context + ": " + quoted(word) + " is out of range");
    return value;
}

bool parse_bool(std::string_view word, const std::string& context) {
    const std::string w = lower(word);
    if (w == "true" || w == "yes" || w == "1") return true;
    if (w == "false" || w == "no" || w == "0") return false;
    throw Error(context + ": " + quoted(word) + " is not True or False");
}

std::vector<std::uint64_t> parse_counts(std::string_view text, std::size_t count, const std::string& context) {
    const auto words = split_words(text);
    check_count(words.size(), count, context);
    std::vector<std::uint64_t> values;
    for (auto w : words) values.push_back(parse_count(w, context));
    return values;
}

std::vector<double> parse_reals(std::string_view text, std::size_t count, const std::string& context) {
    const auto words = split_words(text);
    check_count(words.size(), count, context);
    std::vector<double> values;
    for (auto w : words) values.push_back(parse_real(w, context));
    return values;
}

int parse_dimension(std::string_view text, const std::string& context) {
    const std::uint64_t n = parse_count(text, context);
    if (n != 2 && n != 3)
        throw Error(context + ": " + std::to_string(n) +
                    " is not supported (isokit reads 3-D scalar volumes; 2-D reads as one slice)");
    return static_cast<int>(n);
}

void parse_sizes(std::string_view text, int dimension, const std::string& context, Dims& dims) {
    const auto values = parse_counts(text, static_cast<std::size_t>(dimension), context);
    for (int a = 0; a < 3; ++a) dims[a] = a < dimension ? values[a] : 1;
    for (int a = 0; a < dimension; ++a)
        if (values[a] == 0) throw Error(context + ": size of axis " + std::to_string(a) + " is 0");
}

}  // namespace isokit::io
