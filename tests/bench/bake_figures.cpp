// bench_bake: the figures of issue 18 for one volume, from the library's bake_surface.
//   bench_bake VOLUME FILTER FACES TEXTURE [iso=V] [noise=S] [runs=N] [decimator=meshopt|openmesh] [threads=N]
//              [min_triangles=N] [largest=1]
// VOLUME is a file or a sample spec; FACES is N or P%. Prints one JSON object: counts, the error
// figures (the map's and the coarse mesh's without it, and against the analytic gradient for
// samples, with the fine mesh's own), the stage seconds of every run and their median total.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isokit/bake/bake_pipeline.hpp"
#include "isokit/io/read_volume.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/samples/sample.hpp"

using namespace isokit;

int main(int argc, char** argv) {
    if (argc < 5) {
        std::fprintf(
            stderr,
            "usage: bench_bake VOLUME FILTER FACES TEXTURE [iso=V] [noise=S] [runs=N] [decimator=D] [threads=N] "
            "[min_triangles=N] [largest=1]\n");
        return 2;
    }
    double iso = 0, noise = 0;
    bool has_iso = false;
    int runs = 1;
    BakePipelineOptions o;
    o.faces = parse_face_target(argv[3]);
    o.texture_size = parse_texture_size(argv[4]);
    for (int a = 5; a < argc; ++a) {
        const std::string s = argv[a];
        const std::string value = s.substr(s.find('=') + 1);
        if (s.starts_with("iso=")) iso = std::stod(value), has_iso = true;
        else if (s.starts_with("noise=")) noise = std::stod(value);
        else if (s.starts_with("runs=")) runs = std::stoi(value);
        else if (s.starts_with("decimator=")) o.decimate.decimator = parse_decimator(value);
        else if (s.starts_with("threads=")) o.threads = std::stoi(value);
        else if (s.starts_with("min_triangles=")) o.components.min_triangles = std::stoul(value);
        else if (s.starts_with("largest=")) o.components.largest = value == "1";
        else return std::fprintf(stderr, "bench_bake: unknown argument %s\n", s.c_str()), 2;
    }
    Volume volume;
    if (is_sample_spec(argv[1])) {
        SampleSpec spec = parse_sample_spec(argv[1]);
        spec.noise = noise;
        Sample s = make_sample(spec);
        if (!has_iso) iso = s.iso;
        const AnalyticField truth = s.truth;
        o.truth = [truth](const Vec3& p) {
            const Vec3 g = truth.gradient(p);
            return (-1.0 / length(g)) * g;
        };
        volume = std::move(s.volume);
    } else {
        volume = read_volume(argv[1]);
    }
    const GradientField field(volume, make_filter(parse_filter(argv[2])));
    nlohmann::json j, stages = nlohmann::json::array();
    std::vector<double> totals;
    BakeResult r;
    for (int run = 0; run < runs; ++run) {
        const Timer t;
        r = bake_surface(volume, iso, field, o);
        totals.push_back(t.seconds());
        stages.push_back({{"extract", r.seconds.extract},
                          {"decimate", r.seconds.decimate},
                          {"atlas", r.seconds.atlas},
                          {"tangents", r.seconds.tangents},
                          {"bake", r.seconds.bake},
                          {"measure", r.seconds.measure},
                          {"total", totals.back()}});
    }
    auto stats = [](const AngularErrorStats& s) { return nlohmann::json{{"mean", s.mean}, {"p95", s.p95}}; };
    j["volume"] = argv[1];
    j["filter"] = argv[2];
    j["fine_triangles"] = r.fine_triangles;
    j["faces"] = r.atlas.mesh.triangle_count();
    j["vertices"] = r.atlas.mesh.vertex_count();
    if (o.components.active()) j["components"] = {{"before", r.components_before}, {"after", r.components_after}};
    j["decimator_passes"] = r.decimation.passes;
    j["decimator_fallback"] = r.decimation.fallback;
    j["texture_size"] = r.atlas.texture_size;
    j["charts"] = r.atlas.charts;
    j["atlas_fill"] = r.atlas.fill;
    j["search_distance"] = r.search_distance;
    j["misses"] = r.bake.misses;
    j["samples"] = r.bake.samples;
    j["error"] = stats(r.error.error);
    j["error_without_map"] = stats(r.error.error_without_map);
    if (r.error.truth_error) {
        j["truth_error"] = stats(*r.error.truth_error);
        j["truth_error_without_map"] = stats(*r.error.truth_error_without_map);
        j["fine_truth_error"] = stats(*r.fine_truth_error);
    }
    j["runs"] = stages;
    std::sort(totals.begin(), totals.end());
    j["median_seconds"] = totals[totals.size() / 2];
    std::printf("%s\n", j.dump(1).c_str());
}
