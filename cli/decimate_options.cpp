#include "decimate_options.hpp"

#include "isokit/error.hpp"
#include "options.hpp"
#include "report.hpp"

namespace isokit::cli {

void add_decimate_options(CLI::App& cmd, DecimateCliOptions& o, const std::string& default_faces) {
    o.faces = default_faces;
    auto* faces = cmd.add_option("--faces", o.faces,
                                 "decimate to N faces or to P% of the marching-cubes faces (topology and face "
                                 "orientation kept; vertices keep their filter normals)")
                      ->check(CLI::Validator(
                          [](std::string& s) -> std::string {
                              try {
                                  (void)parse_face_target(s, "--faces");
                              } catch (const Error& e) {  // CLI11 names the option itself
                                  const std::string m = e.what(), prefix = "--faces: ";
                                  return m.starts_with(prefix) ? m.substr(prefix.size()) : m;
                              }
                              return {};
                          },
                          "N|P%", "faces"));
    if (!default_faces.empty()) faces->capture_default_str();
    cmd.add_option("--decimator", o.decimator,
                   "meshopt (meshopt_simplify, flip and topology checked; collapse where they fail), collapse "
                   "(quadric edge collapse, link condition and face side checked at each step) or openmesh "
                   "(OpenMesh Decimater: quadric priority, normal-flip and aspect-ratio limits)")
        ->check(CLI::IsMember({"meshopt", "collapse", "openmesh"}))
        ->capture_default_str();
}

std::size_t resolve_faces(const DecimateCliOptions& o, std::size_t fine_faces) {
    try {
        return resolve_face_target(parse_face_target(o.faces, "--faces"), fine_faces, "--faces");
    } catch (const Error& e) {
        throw CLI::ValidationError(e.what());
    }
}

void warn_shortfall(const DecimateStats& stats, double iso) {
    if (stats.reached()) return;
    warn("iso " + format_number(iso) + ": decimated to " + std::to_string(stats.faces) + " faces, not the " +
         std::to_string(stats.target_faces) + " asked for: " + stats.shortfall +
         "; --close-handles R or --min-triangles N change the topology (see --help)");
}

}  // namespace isokit::cli
