#pragma once
// The options of commands that write or show a scene of iso-surfaces: several iso values, the
// glTF frame (--unit, --up), colours, and what part of the surface to keep (--region, --largest,
// --min-triangles). Parsing and checks only; the work is library calls (marching_cubes with
// MarchingCubesOptions::region, filter_components, gltf_root).
#include <CLI/CLI.hpp>

#include <array>
#include <string>
#include <vector>

#include "isokit/mesh_components.hpp"
#include "isokit/surface/marching_cubes.hpp"
#include "options.hpp"

namespace isokit::cli {

struct SceneOptions {
    std::vector<double> isos;         // --iso V1,V2,... (finite)
    std::string unit;                 // --unit; empty: from the volume
    std::string up = "+z";            // --up
    std::vector<std::string> colors;  // --colors, sRGB hex
    std::string region;               // --region X0:X1,Y0:Y1,Z0:Z1
    ComponentFilter components;       // --largest, --min-triangles
    double close_handles = 0;         // --close-handles R (voxels); 0: the topology as it is
};

// --iso V1,V2,...: one surface per value (finite, each at most once).
void add_iso_list_option(CLI::App& cmd, std::vector<double>& isos);
// --unit, --up, and --colors unless `colors` is false (points have no material).
void add_frame_options(CLI::App& cmd, SceneOptions& o, bool colors = true);
// --region, --largest, --min-triangles, --close-handles.
void add_surface_filter_options(CLI::App& cmd, SceneOptions& o);

// `volume` closed by --close-handles (close_inside, kept in `closed`), or `volume` itself without it.
const Volume& volume_to_extract(const SceneOptions& o, const Volume& volume, Volume& closed);

// The first iso value, for the checks and the filter choice that take one.
std::optional<double> first_iso(const SceneOptions& o);

// The iso values: --iso, else the volume's natural one (samples). Each is checked against the
// value range (a warning for one outside it).
std::vector<double> resolve_isos(const SceneOptions& o, const LoadedVolume& loaded);

// The region as index ranges of `dims`; an empty --region is the whole volume. Throws
// CLI::ValidationError for a malformed one, a range outside the volume or one with fewer than 2
// grid points.
IndexRegion resolve_region(const std::string& region, const Dims& dims);

// Checks --unit, --up and --colors without data; throws CLI::ValidationError.
void check_frame_options(const SceneOptions& o);

// The length unit of the world coordinates: --unit, else the volume's own, else mm for scans
// (files and slice stacks) and "1" for samples and raw files.
std::string world_unit(const SceneOptions& o, const LoadedVolume& loaded, const VolumeOptions& volume);

// The glTF root node: world_unit in metres, --up to +Y, the forward axis (anterior for LPS/RAS) to +Z.
std::array<double, 16> scene_root(const SceneOptions& o, const LoadedVolume& loaded, const VolumeOptions& volume);

// Linear RGBA of surface i: --colors[i] (sRGB), else isokit's palette.
std::array<float, 4> surface_color(const SceneOptions& o, std::size_t i);

}  // namespace isokit::cli
