#pragma once
// Built-in synthetic volumes with their exact analytic value and gradient, so that normal error can
// be measured. Specs: "sample:sphere", "sample:torus", "sample:marschner-lobb", with an optional
// size "sample:torus:128x128x64" and voxel type "sample:sphere:512x512x512:u8".
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "isokit/vec.hpp"
#include "isokit/volume.hpp"

namespace isokit {

enum class SampleKind { sphere, torus, marschner_lobb };

struct SampleSpec {
    SampleKind kind = SampleKind::sphere;
    Dims dims{0, 0, 0};                     // 0: the sample's default size
    std::optional<VoxelType> type;          // default f32
    double noise = 0.0;                     // Gaussian noise sigma, fraction of the value range
    std::uint64_t seed = 1;
};

// The continuous function the volume samples, in physical coordinates.
struct AnalyticField {
    std::function<double(const Vec3&)> value;
    std::function<Vec3(const Vec3&)> gradient;
};

struct Sample {
    Volume volume;
    AnalyticField truth;  // of the noise-free, unquantised function (value units of the volume)
    double iso = 0;       // the sample's natural iso value
    std::string description;
};

bool is_sample_spec(std::string_view text);
// Throws Error naming the text for an unknown sample, a bad size or type.
SampleSpec parse_sample_spec(std::string_view text);
Sample make_sample(const SampleSpec& spec);

// Directory holding the small real volumes shipped in samples/data.
std::string samples_data_dir();

}  // namespace isokit
