#pragma once
// Built-in synthetic volumes with their exact analytic value and gradient, so that normal error can
// be measured. Specs: "sample:sphere", "sample:torus", "sample:marschner-lobb", with an optional
// size "sample:torus:128x128x64" and voxel type "sample:sphere:512x512x512:u8".
//
// Value convention: the region above `iso` is inside; the outward normal is -grad f / |grad f|.
// Integer-typed samples map the grid's value range linearly onto the type's range and set
// Volume::scale/offset, so Volume values (and gradients computed from them) stay in the units of
// the analytic function.
#include <cstddef>
#include <cstdint>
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
    Dims dims{0, 0, 0};             // 0: the sample's default size
    std::optional<VoxelType> type;  // default f32
    double noise = 0.0;             // Gaussian noise sigma, fraction of the value range
    std::uint64_t seed = 1;
    std::size_t max_bytes = 0;  // voxel memory limit (0: physical memory)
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

// True when `text` starts with "sample:" (it is then parsed, never opened as a file).
bool is_sample_spec(std::string_view text);
// Parses "sample:NAME[:NXxNYxNZ][:TYPE]". Throws Error naming the text for an unknown sample, a
// bad size (zero, not a number, overflowing) or an unknown type.
SampleSpec parse_sample_spec(std::string_view text);
// Name used in specs: "sphere", "torus", "marschner-lobb".
std::string_view sample_name(SampleKind kind);
// Builds the volume (parallel; the same voxels for any thread count) with its truth and iso.
// Throws Error for a size the sample cannot use, negative/non-finite noise, or too much memory.
Sample make_sample(const SampleSpec& spec);
// The same sample without voxels: geometry (dims, spacing, origin), truth, iso and description.
// Cheap; for code that only needs the analytic function. Noise and type are ignored.
Sample make_sample_field(const SampleSpec& spec);

// A standard normal deviate that depends only on (seed, index): the noise of voxel `index`.
// Counter-based, so noise is reproducible and independent of thread count and visiting order.
double gaussian_deviate(std::uint64_t seed, std::uint64_t index);

// The parameters of sample:torus for given dims (see torus.cpp for the implicit function), so
// that tests and benchmarks can find its rings and waves. Throws Error if dims are too small.
struct TorusParameters {
    Vec3 centre{0, 0, 0};        // voxel units = physical units (spacing 1, origin 0)
    double major_radius = 0;     // R = 2 r
    double minor_radius = 0;     // r
    int k = 0;                   // periods of the phi-wave around the ring
    int m = 0;                   // periods of the theta-wave around the minor circle
    double amplitude_phi = 0;    // voxels
    double amplitude_theta = 0;  // voxels
    double envelope_sigma = 0;   // voxels: width of the Gaussian that confines the waves to the surface
    double saturation = 0;       // voxels: f = saturation * tanh(g / saturation)
};
TorusParameters torus_parameters(const Dims& dims);

// Directory holding the small real volumes shipped in samples/data.
std::string samples_data_dir();

}  // namespace isokit
