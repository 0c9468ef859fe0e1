#include "isokit/bake/bake_figures.hpp"

namespace isokit {

std::vector<Figure> decimation_figures(const DecimateStats& d, const std::string& prefix) {
    return {{prefix + "target", d.target_faces},
            {prefix + "floor", d.floor_faces},
            {prefix + "reached", d.reached()},
            {prefix + "reason", d.shortfall},
            {prefix + "passes", std::size_t(d.passes)},
            {prefix + "fallback", d.fallback},
            {prefix + "seconds", d.seconds}};
}

std::vector<Figure> bake_figures(const BakeResult& r) {
    std::vector<Figure> f = {{"faces", r.atlas.mesh.triangle_count()},
                             {"vertices", r.atlas.mesh.vertex_count()},
                             {"fine_triangles", r.fine_triangles}};
    if (r.components_filtered) {
        f.push_back({"components.before", r.components_before});
        f.push_back({"components.after", r.components_after});
    }
    for (Figure& d : decimation_figures(r.decimation, "decimation.")) f.push_back(std::move(d));
    f.push_back({"texture_size", std::size_t(r.atlas.texture_size)});
    f.push_back({"charts", std::size_t(r.atlas.charts)});
    f.push_back({"atlas_fill", r.atlas.fill});
    f.push_back({"search_distance", r.search_distance});
    f.push_back({"max_offset", r.bake.max_offset});
    f.push_back({"misses", r.bake.misses});
    f.push_back({"error_samples", r.error.samples});
    const bool measured = r.error.samples > 0;
    auto stats = [&](const std::string& name, const AngularErrorStats* s) {
        if (!s) f.push_back({name, std::monostate{}});
        else f.push_back({name + ".mean", s->mean}), f.push_back({name + ".p95", s->p95});
    };
    stats("error", measured ? &r.error.error : nullptr);
    stats("error_without_map", measured ? &r.error.error_without_map : nullptr);
    if (measured && r.error.truth_error) {
        stats("truth_error", &*r.error.truth_error);
        stats("truth_error_without_map", &*r.error.truth_error_without_map);
    }
    if (r.fine_truth_error) stats("fine_truth_error", &*r.fine_truth_error);
    const BakeStages& s = r.seconds;
    for (const auto& [name, seconds] : {std::pair<const char*, double>{"extract", s.extract},
                                        {"decimate", s.decimate},
                                        {"atlas", s.atlas},
                                        {"tangents", s.tangents},
                                        {"bake", s.bake},
                                        {"measure", s.measure}})
        f.push_back({std::string("stages.") + name, seconds});
    return f;
}

std::vector<std::pair<std::string, double>> bake_file_figures(const BakeResult& r, const std::string& suffix) {
    std::vector<std::pair<std::string, double>> f = {{"fine_triangles" + suffix, double(r.fine_triangles)},
                                                     {"faces" + suffix, double(r.atlas.mesh.triangle_count())},
                                                     {"texture_size" + suffix, double(r.atlas.texture_size)}};
    if (r.error.samples) {
        f.push_back({"bake_error_mean" + suffix, r.error.error.mean});
        f.push_back({"bake_error_p95" + suffix, r.error.error.p95});
        f.push_back({"bake_error_without_map_mean" + suffix, r.error.error_without_map.mean});
        f.push_back({"bake_error_without_map_p95" + suffix, r.error.error_without_map.p95});
    }
    return f;
}

}  // namespace isokit
