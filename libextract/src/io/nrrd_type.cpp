#include "nrrd_type.hpp"

#include <array>
#include <utility>

#include "isokit/error.hpp"
#include "text_fields.hpp"

namespace isokit::io {

namespace {
using Spelling = std::pair<std::string_view, VoxelType>;
constexpr std::array spellings{
    Spelling{"signed char", VoxelType::i8},
    Spelling{"int8", VoxelType::i8},
    Spelling{"int8_t", VoxelType::i8},
    Spelling{"uchar", VoxelType::u8},
    Spelling{"unsigned char", VoxelType::u8},
    Spelling{"uint8", VoxelType::u8},
    Spelling{"uint8_t", VoxelType::u8},
    Spelling{"short", VoxelType::i16},
    Spelling{"short int", VoxelType::i16},
    Spelling{"signed short", VoxelType::i16},
    Spelling{"signed short int", VoxelType::i16},
    Spelling{"int16", VoxelType::i16},
    Spelling{"int16_t", VoxelType::i16},
    Spelling{"ushort", VoxelType::u16},
    Spelling{"unsigned short", VoxelType::u16},
    Spelling{"unsigned short int", VoxelType::u16},
    Spelling{"uint16", VoxelType::u16},
    Spelling{"uint16_t", VoxelType::u16},
    Spelling{"int", VoxelType::i32},
    Spelling{"signed int", VoxelType::i32},
    Spelling{"int32", VoxelType::i32},
    Spelling{"int32_t", VoxelType::i32},
    Spelling{"uint", VoxelType::u32},
    Spelling{"unsigned int", VoxelType::u32},
    Spelling{"uint32", VoxelType::u32},
    Spelling{"uint32_t", VoxelType::u32},
    Spelling{"float", VoxelType::f32},
    Spelling{"double", VoxelType::f64},
};
constexpr std::array<std::string_view, 12> wide_ints{
    "longlong", "long long", "long long int", "signed long long",   "signed long long int",
    "int64",    "int64_t",   "ulonglong",     "unsigned long long", "unsigned long long int",
    "uint64",   "uint64_t"};
}  // namespace

VoxelType parse_nrrd_type(std::string_view spelling, const std::string& context) {
    // Spellings are case-sensitive in the format, but words may be separated by any whitespace.
    std::string norm;
    for (auto w : split_words(spelling)) {
        if (!norm.empty()) norm += ' ';
        norm += w;
    }
    for (const auto& [name, type] : spellings)
        if (name == norm) return type;
    for (auto name : wide_ints)
        if (name == norm)
            throw Error(context + ": type '" + norm +
                        "' (64-bit integers) is not supported: isokit volumes hold at most 32-bit integers; "
                        "convert the volume to int32 or double");
    if (norm == "block")
        throw Error(context + ": type 'block' (opaque blocks) is not supported: voxels must be numbers");
    throw Error(context + ": unknown type '" + norm +
                "' (expected a NRRD type such as uchar, short, ushort, int, uint, float, double)");
}

std::string_view nrrd_type_name(VoxelType type) {
    switch (type) {
        case VoxelType::u8:
            return "uint8";
        case VoxelType::i8:
            return "int8";
        case VoxelType::u16:
            return "uint16";
        case VoxelType::i16:
            return "int16";
        case VoxelType::u32:
            return "uint32";
        case VoxelType::i32:
            return "int32";
        case VoxelType::f32:
            return "float";
        case VoxelType::f64:
            return "double";
    }
    return "uint8";
}

}  // namespace isokit::io
