#include "text_voxels.hpp"

#include <charconv>
#include <cstring>
#include <limits>
#include <vector>

#include "isokit/error.hpp"

namespace isokit::io {

namespace {

constexpr std::size_t block = std::size_t{1} << 16;
constexpr std::size_t longest_number = 64;  // digits, sign, exponent: far more than any type needs

bool separator(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v' || c == ','; }

// Yields the file's tokens (runs of non-separators) one at a time, reading it in blocks.
class Tokens {
public:
    Tokens(InputFile& file, std::uint64_t offset) : file_(file), buffer_(block + longest_number) { file_.seek(offset); }

    // The next token, or an empty view at the end of the file. Valid until the next call.
    std::string_view next(const std::string& where) {
        for (;;) {
            while (pos_ < end_ && separator(buffer_[pos_])) ++pos_;
            if (pos_ < end_) {
                std::size_t stop = pos_;
                while (stop < end_ && !separator(buffer_[stop])) ++stop;
                if (stop < end_ || at_end_) {
                    const std::string_view token(buffer_.data() + pos_, stop - pos_);
                    pos_ = stop;
                    return token;
                }
                // The token runs on into the next block: keep its start, then read more.
                if (stop - pos_ > longest_number)
                    throw Error(where + ": a value of more than " + std::to_string(longest_number) + " characters");
            } else if (at_end_) {
                return {};
            }
            const std::size_t kept = end_ - pos_;
            std::memmove(buffer_.data(), buffer_.data() + pos_, kept);
            pos_ = 0;
            end_ = kept + file_.read_some(buffer_.data() + kept, buffer_.size() - kept);
            at_end_ = end_ < buffer_.size();
        }
    }

private:
    InputFile& file_;
    std::vector<char> buffer_;
    std::size_t pos_ = 0, end_ = 0;
    bool at_end_ = false;
};

template <class T>
void parse_all(Tokens& tokens, std::size_t count, T* out, const std::string& where) {
    for (std::size_t i = 0; i < count; ++i) {
        const std::string_view t = tokens.next(where);
        if (t.empty())
            throw Error(where + ": data is short: the text holds " + std::to_string(i) + " values, " +
                        std::to_string(count) + " expected");
        const char* first = t.data();
        if (*first == '+') ++first;  // from_chars takes no plus sign
        const char* last = t.data() + t.size();
        T v{};
        std::from_chars_result r{};
        if constexpr (std::is_integral_v<T>) {
            std::int64_t wide = 0;
            r = std::from_chars(first, last, wide);
            if (r.ec == std::errc() && r.ptr == last &&
                (wide < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
                 wide > static_cast<std::int64_t>(std::numeric_limits<T>::max())))
                throw Error(where + ": value " + std::to_string(i) + " '" + std::string(t) +
                            "' is outside the range of " + std::string(type_name(voxel_type_of<T>::value)));
            v = static_cast<T>(wide);
        } else {
            r = std::from_chars(first, last, v);
        }
        if (r.ec != std::errc() || r.ptr != last)
            throw Error(where + ": value " + std::to_string(i) + " '" + std::string(t) + "' is not " +
                        (std::is_integral_v<T> ? "a whole number" : "a number"));
        out[i] = v;
    }
}

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

}  // namespace

void read_ascii_voxels(InputFile& file, std::uint64_t offset, VoxelType type, std::size_t count, void* out,
                       const std::string& where) {
    Tokens tokens(file, offset);
    switch (type) {
        case VoxelType::u8:
            parse_all(tokens, count, static_cast<std::uint8_t*>(out), where);
            break;
        case VoxelType::i8:
            parse_all(tokens, count, static_cast<std::int8_t*>(out), where);
            break;
        case VoxelType::u16:
            parse_all(tokens, count, static_cast<std::uint16_t*>(out), where);
            break;
        case VoxelType::i16:
            parse_all(tokens, count, static_cast<std::int16_t*>(out), where);
            break;
        case VoxelType::u32:
            parse_all(tokens, count, static_cast<std::uint32_t*>(out), where);
            break;
        case VoxelType::i32:
            parse_all(tokens, count, static_cast<std::int32_t*>(out), where);
            break;
        case VoxelType::f32:
            parse_all(tokens, count, static_cast<float*>(out), where);
            break;
        case VoxelType::f64:
            parse_all(tokens, count, static_cast<double*>(out), where);
            break;
    }
}

void read_hex_bytes(InputFile& file, std::uint64_t offset, std::size_t bytes, void* out, const std::string& where) {
    auto* dst = static_cast<unsigned char*>(out);
    std::vector<char> buffer(block);
    file.seek(offset);
    std::size_t done = 0;
    int high = -1;  // the first digit of a pair, once read
    std::uint64_t position = offset;
    while (done < bytes) {
        const std::size_t got = file.read_some(buffer.data(), buffer.size());
        if (got == 0) break;
        for (std::size_t i = 0; i < got && done < bytes; ++i, ++position) {
            const char c = buffer[i];
            if (high < 0 && separator(c) && c != ',') continue;
            const int d = hex_digit(c);
            if (d < 0)
                throw Error(
                    where + ": byte " + std::to_string(position) + " of the hex data is '" +
                    (c >= 32 && c < 127 ? std::string(1, c) : "\\x" + std::to_string(static_cast<unsigned char>(c))) +
                    "', not a hex digit");
            if (high < 0) {
                high = d;
            } else {
                dst[done++] = static_cast<unsigned char>(high * 16 + d);
                high = -1;
            }
        }
    }
    if (done < bytes)
        throw Error(where + ": data is short: the hex text holds " + std::to_string(done) + " bytes, " +
                    std::to_string(bytes) + " expected");
}

}  // namespace isokit::io
