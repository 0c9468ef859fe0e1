#include "isokit/metrics/filter_comparison.hpp"

#include <cmath>
#include <deque>

#include "isokit/error.hpp"
#include "isokit/gradient/gradient_field.hpp"

namespace isokit {

FilterComparison compare_filters(const Volume& volume, double iso, const std::vector<FilterSpec>& specs,
                                 const FilterComparisonOptions& options) {
    if (specs.empty()) throw Error("filter comparison: no filter to compare");
    if (!std::isfinite(iso)) throw Error("filter comparison: the iso value must be finite");
    auto stage = [&](const std::string& name) {
        if (options.on_stage) options.on_stage(name);
    };
    FilterComparison out;
    for (const FilterSpec& spec : specs) out.filters.push_back({spec, make_filter(spec), {}, std::nullopt});
    if (options.reference) out.reference = make_filter(*options.reference);
    out.against_truth = !out.reference && static_cast<bool>(options.truth);

    stage("marching cubes, " + std::to_string(specs.size()) + (specs.size() == 1 ? " filter" : " filters"));
    MultiNormalMesh surface;
    {
        std::deque<GradientField> fields;  // emplace_back never moves them
        std::vector<const GradientField*> field_list;
        for (const ComparedFilter& f : out.filters) field_list.push_back(&fields.emplace_back(volume, f.filter));
        MarchingCubesOptions mc;
        mc.threads = options.threads;
        mc.frame = options.frame;
        surface = marching_cubes_multi(volume, iso, field_list, mc, &out.extraction);
    }  // the fields' caches go before the errors are measured
    for (std::size_t f = 0; f < out.filters.size(); ++f) out.filters[f].normals = std::move(surface.normals[f]);
    out.positions = std::move(surface.positions);
    out.indices = std::move(surface.indices);

    if (!out.measured()) return out;
    std::optional<GradientField> reference_field;
    GradientFunction against = options.truth;
    if (out.reference) {
        reference_field.emplace(volume, *out.reference);
        against = [&](const Vec3& p) { return reference_field->interpolate(p); };
    }
    // Truth and reference field are both known in the index frame; the surface is in options.frame.
    if (options.frame == Frame::world) against = world_gradient(volume, against);
    for (ComparedFilter& f : out.filters) {
        stage("angular error, " + f.filter.name);
        f.error = normal_errors(out.positions, f.normals, against, options.threads);
    }
    return out;
}

}  // namespace isokit
