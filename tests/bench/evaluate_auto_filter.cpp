// How close `--gradient auto` comes to the best fixed filter, case by case (issue 15).
//
//   evaluate_auto_filter cases [OUT.md [FIRST LAST [SEED]]]
//       for every case (or cases FIRST..LAST, counted from 0, to split the run): what auto picks, the measured mean
//       angular error of the marching-cubes vertex normals with that pick, the best of all fixed filters (every
//       candidate auto weighs, each run as a fixed choice) and the ratio; then the worst and the average ratio.
//       SEED (default 7) draws the noise: another seed gives the same volumes with fresh noise.
//   evaluate_auto_filter explain CASE [SEED]
//       for case CASE (counted from 0, as in the table; SEED as for cases): every candidate's
//       estimated error (and its bias and noise shares) next to its measured error, the noise
//       sigma (the added noise's where known, and the residual estimate's), the surface slope the
//       estimate used next to the true median |grad f| at the same vertices, and (on noisy cases)
//       the noise at the vertices along the edge and across it against the unconditional.
//   evaluate_auto_filter sweep [SEEDS]
//       fields with next to no bias for any smoother -- a tilted plane (which meets the volume's faces)
//       and a sphere (which does not; also on 1 x 1 x 2.5 voxels) -- at relative noise 0.25 to 3, over
//       SEEDS noise draws (default 3): the biases each smoother is estimated to have there, against
//       its measured error. What the estimate reads as bias on such fields is the misfit of its noise
//       model, since the truth is exact to well under a degree.
//   evaluate_auto_filter time VOLUME [ISO]
//       the time of the choice against one extraction (marching cubes with normals, all cores,
//       median of 5) of the chosen filter.
//   evaluate_auto_filter repeat N VOLUME [ISO]
//       the choice alone, N times, for a profiler (`perf record build/tests/evaluate_auto_filter repeat
//       100 ...`): the volume is made once, so the choice dominates the profile.
//
// The cases: isokit's held-out validation set (sphere 80^3, torus 160x160x80, Marschner-Lobb 48^3
// and 80^3 at noise 0, 1, 3 and 7 %, seed 7), and volumes generated here that isokit's samples do
// not contain -- an ellipsoid and a metaball blend on anisotropic grids, a gyroid, a wavy height
// field and (cases 48-55, added later so the first 48 keep their numbers) a rolling one -- at noise
// 0 to 5 %, stored as f32, u16 and u8 (quantised after the noise).
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"
#include "isokit/gradient/auto_filter.hpp"
#include "isokit/gradient/filter_risk.hpp"
#include "isokit/gradient/gradient_field.hpp"
#include "isokit/io/read_volume.hpp"
#include "isokit/metrics/filter_benchmark.hpp"
#include "isokit/metrics/timer.hpp"
#include "isokit/otsu_threshold.hpp"
#include "isokit/samples/sample.hpp"
#include "isokit/surface/marching_cubes.hpp"

using namespace isokit;

namespace {

struct Case {
    std::string name;
    Volume volume;
    double iso = 0;
    GradientFunction truth;
    double sigma = std::nan("");  // the added noise's standard deviation, where known
};

Case sample_case(const char* spec, double noise, std::uint64_t seed) {
    SampleSpec s = parse_sample_spec(spec);
    s.noise = noise;
    s.seed = seed;
    Sample m = make_sample(s);
    char name[160];
    std::snprintf(name, sizeof name, "%s noise %g", spec, noise);
    return {name, std::move(m.volume), m.iso, m.truth.gradient};
}

// An analytic field on a grid: f(p) at physical positions p = i * spacing.
struct Field {
    std::string name;
    Dims dims;
    Vec3 spacing;
    std::function<double(const Vec3&)> f;
    std::function<Vec3(const Vec3&)> grad;
    double iso;
};

template <class T>
void store(Volume& v, const std::vector<double>& values, double lo, double hi) {
    auto& out = std::get<std::vector<T>>(v.voxels);
    if constexpr (std::is_floating_point_v<T>) {
        for (std::size_t i = 0; i < values.size(); ++i) out[i] = static_cast<T>(values[i]);
    } else {
        const double top = double(std::numeric_limits<T>::max());
        v.scale = (hi - lo) / top;
        v.offset = lo;
        for (std::size_t i = 0; i < values.size(); ++i)
            out[i] = static_cast<T>(std::clamp(std::round((values[i] - lo) / v.scale), 0.0, top));
    }
}

// How field_case reads its noise level: as a fraction of the field's value range on the grid (the
// table's cases), or as a standard deviation in value units (the sweep's, on fields of slope 1).
enum class NoiseUnit { range_fraction, value };

Case field_case(const Field& field, double noise, VoxelType type, std::uint64_t seed,
                NoiseUnit unit = NoiseUnit::range_fraction) {
    Volume v = make_volume(field.dims, type, field.name);
    v.spacing = field.spacing;
    std::vector<double> values(v.voxel_count());
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t k = 0; k < field.dims[2]; ++k)
        for (std::size_t j = 0; j < field.dims[1]; ++j)
            for (std::size_t i = 0; i < field.dims[0]; ++i) {
                const double x = field.f(v.position(double(i), double(j), double(k)));
                values[v.index(i, j, k)] = x;
                lo = std::min(lo, x), hi = std::max(hi, x);
            }
    const double sd = unit == NoiseUnit::value ? noise : noise * (hi - lo);
    double nlo = INFINITY, nhi = -INFINITY;
    for (std::size_t n = 0; n < values.size(); ++n) {
        values[n] += sd * gaussian_deviate(seed, n);
        nlo = std::min(nlo, values[n]), nhi = std::max(nhi, values[n]);
    }
    switch (type) {
        case VoxelType::u8:
            store<std::uint8_t>(v, values, nlo, nhi);
            break;
        case VoxelType::u16:
            store<std::uint16_t>(v, values, nlo, nhi);
            break;
        default:
            store<float>(v, values, nlo, nhi);
    }
    char name[200];
    std::snprintf(name, sizeof name, "%s %s noise %g", field.name.c_str(), std::string(type_name(type)).c_str(), noise);
    v.source = name;
    return {name, std::move(v), field.iso, field.grad, sd};
}

std::vector<Field> generated_fields() {
    std::vector<Field> out;
    {  // ellipsoid, anisotropic voxels (slices 2.5x thicker), semi-axes 30, 22, 40 (physical)
        const Vec3 c{40, 40, 50}, a{30, 22, 40};
        out.push_back({"ellipsoid 80x80x40 spacing 1,1,2.5",
                       {80, 80, 40},
                       {1, 1, 2.5},
                       [=](const Vec3& p) {
                           double s = 0;
                           for (int i = 0; i < 3; ++i) s += (p[i] - c[i]) * (p[i] - c[i]) / (a[i] * a[i]);
                           return 1.0 - std::sqrt(s);
                       },
                       [=](const Vec3& p) {
                           double s = 0;
                           for (int i = 0; i < 3; ++i) s += (p[i] - c[i]) * (p[i] - c[i]) / (a[i] * a[i]);
                           const double r = std::max(std::sqrt(s), 1e-12);
                           Vec3 g;
                           for (int i = 0; i < 3; ++i) g[i] = -(p[i] - c[i]) / (a[i] * a[i] * r);
                           return g;
                       },
                       0.0});
    }
    {  // metaballs: five Gaussians of different widths, spacing 0.8 x 1.0 x 1.3
        struct Ball {
            Vec3 c;
            double w, s;
        };
        const std::vector<Ball> balls{{{22, 30, 30}, 1.0, 9},
                                      {{40, 32, 36}, 0.8, 6},
                                      {{30, 50, 44}, 1.1, 8},
                                      {{48, 20, 50}, 0.7, 4},
                                      {{26, 22, 58}, 0.9, 5}};
        out.push_back({"metaballs 80x72x64 spacing 0.8,1,1.3",
                       {80, 72, 64},
                       {0.8, 1.0, 1.3},
                       [=](const Vec3& p) {
                           double v = 0;
                           for (const auto& b : balls) {
                               const Vec3 d = p - b.c;
                               v += b.w * std::exp(-dot(d, d) / (2 * b.s * b.s));
                           }
                           return v;
                       },
                       [=](const Vec3& p) {
                           Vec3 g{0, 0, 0};
                           for (const auto& b : balls) {
                               const Vec3 d = p - b.c;
                               g = g + (-b.w * std::exp(-dot(d, d) / (2 * b.s * b.s)) / (b.s * b.s)) * d;
                           }
                           return g;
                       },
                       0.5});
    }
    {  // gyroid with a 20-voxel period
        const double k = 2 * std::numbers::pi / 20;
        out.push_back({"gyroid 64x64x64 period 20",
                       {64, 64, 64},
                       {1, 1, 1},
                       [=](const Vec3& p) {
                           const double x = k * p[0], y = k * p[1], z = k * p[2];
                           return std::sin(x) * std::cos(y) + std::sin(y) * std::cos(z) + std::sin(z) * std::cos(x);
                       },
                       [=](const Vec3& p) {
                           const double x = k * p[0], y = k * p[1], z = k * p[2];
                           return Vec3{k * (std::cos(x) * std::cos(y) - std::sin(z) * std::sin(x)),
                                       k * (-std::sin(x) * std::sin(y) + std::cos(y) * std::cos(z)),
                                       k * (-std::sin(y) * std::sin(z) + std::cos(z) * std::cos(x))};
                       },
                       0.3});
    }
    {  // wavy height field z = 24 + 4 sin(x / 5) cos(y / 7), spacing 1 x 1 x 0.6
        out.push_back({"height field 96x96x80 spacing 1,1,0.6",
                       {96, 96, 80},
                       {1, 1, 0.6},
                       [](const Vec3& p) { return 24 + 4 * std::sin(p[0] / 5) * std::cos(p[1] / 7) - p[2]; },
                       [](const Vec3& p) {
                           return Vec3{0.8 * std::cos(p[0] / 5) * std::cos(p[1] / 7),
                                       -4.0 / 7 * std::sin(p[0] / 5) * std::sin(p[1] / 7), -1.0};
                       },
                       0.0});
    }
    {  // a second, gentler height field with a tilt, added after the table's first 48 cases
        out.push_back(
            {"rolling height field 72x72x48 spacing 1,1,0.7",
             {72, 72, 48},
             {1, 1, 0.7},
             [](const Vec3& p) { return 16 + 4 * std::sin(p[0] / 9) * std::cos(p[1] / 11) + 0.05 * p[0] - p[2]; },
             [](const Vec3& p) {
                 return Vec3{4.0 / 9 * std::cos(p[0] / 9) * std::cos(p[1] / 11) + 0.05,
                             -4.0 / 11 * std::sin(p[0] / 9) * std::sin(p[1] / 11), -1.0};
             },
             0.0});
    }
    return out;
}

// `seed` draws the noise: 7 gives the table in BENCHMARKS.md; any other, fresh noise on the same volumes.
std::vector<Case> all_cases(std::uint64_t seed = 7) {
    std::vector<Case> out;
    for (const char* v : {"sample:sphere:80x80x80", "sample:torus:160x160x80", "sample:marschner-lobb:48x48x48",
                          "sample:marschner-lobb:80x80x80"})
        for (double n : {0.0, 0.01, 0.03, 0.07}) out.push_back(sample_case(v, n, seed));
    seed += 4;
    for (const Field& f : generated_fields()) {
        for (double n : {0.0, 0.005, 0.02, 0.05}) out.push_back(field_case(f, n, VoxelType::f32, seed++));
        out.push_back(field_case(f, 0.0, VoxelType::u8, seed++));
        out.push_back(field_case(f, 0.01, VoxelType::u8, seed++));
        out.push_back(field_case(f, 0.0, VoxelType::u16, seed++));
        out.push_back(field_case(f, 0.03, VoxelType::u16, seed++));
    }
    return out;
}

int run_cases(const std::string& out_path, std::size_t first, std::size_t last, std::uint64_t seed = 7) {
    const std::vector<FilterSpec> fixed = auto_filter_candidates();
    std::ostringstream md;
    md << "| case | auto picks | auto error | best fixed filter | best error | ratio |\n|---|---|---|---|---|---|\n";
    double sum_ratio = 0, worst = 0, sum_auto = 0, sum_best = 0;
    int over = 0, n = 0;
    char buf[512];
    const std::vector<Case> cases = all_cases(seed);
    for (std::size_t i = first; i <= last && i < cases.size(); ++i) {
        const Case& c = cases[i];
        const AutoFilterChoice choice = choose_filter(c.volume, c.iso);
        FilterBenchmarkOptions opt;
        opt.repeat = 1;
        const FilterBenchmark b = benchmark_filters(c.volume, c.iso, fixed, c.truth, opt);
        double auto_err = -1, best_err = INFINITY;
        std::string best;
        for (const auto& r : b.rows) {
            if (!r.error) throw Error(c.name + ": no error measured for " + r.name);
            if (r.name == choice.name) auto_err = r.error->mean;
            if (r.error->mean < best_err) best_err = r.error->mean, best = r.name;
        }
        if (auto_err < 0) throw Error(c.name + ": auto's pick " + choice.name + " is not among the fixed filters");
        // Clean smooth volumes reach hundredths of a degree, where no user sees a difference: errors
        // below 0.1 degree count as 0.1.
        const double ratio = std::max(auto_err, 0.1) / std::max(best_err, 0.1);
        sum_ratio += ratio, sum_auto += auto_err, sum_best += best_err, ++n;
        worst = std::max(worst, ratio);
        if (ratio > 1.10) ++over;
        std::snprintf(buf, sizeof buf, "| %s | %s (est. %.2f) | %.2f | %s | %.2f | %.3f |\n", c.name.c_str(),
                      choice.name.c_str(), choice.predicted_error, auto_err, best.c_str(), best_err, ratio);
        md << buf;
        std::cout << buf << std::flush;
    }
    std::snprintf(buf, sizeof buf,
                  "\n%d cases, %zu fixed filters: auto / best averages **%.3f** (mean error %.2f against %.2f deg), "
                  "worst **%.3f**; %d cases more than 10 %% above the best.\n",
                  n, fixed.size(), sum_ratio / n, sum_auto / n, sum_best / n, worst, over);
    md << buf;
    std::cout << buf;
    if (!out_path.empty()) write_file_atomically(out_path, md.str());
    return 0;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// The noise sweep (see the header): per field, relative noise and draw, the estimated bias share of
// a few smoothers and the pick, next to their measured errors.
int run_sweep(std::uint64_t seeds) {
    const double n = 72;
    const Vec3 normal = [] {
        const Vec3 d{0.48, 0.6, 0.64};
        return (1.0 / std::sqrt(dot(d, d))) * d;
    }();
    const Vec3 middle{n / 2, n / 2, n / 2};
    auto sphere = [](const Vec3& c, double radius) {
        return std::make_pair([=](const Vec3& p) { return std::sqrt(dot(p - c, p - c)) - radius; },
                              [=](const Vec3& p) { return (1.0 / std::sqrt(dot(p - c, p - c))) * (p - c); });
    };
    const auto [round_f, round_g] = sphere(middle + Vec3{0.3, 0.1, -0.2}, 26);
    // 36 slices of 2.5: 90 deep, the sphere 7.6 slices from either face.
    const auto [flat_f, flat_g] = sphere(Vec3{n / 2 + 0.3, n / 2 + 0.1, 45.2}, 26);
    const std::vector<Field> fields{
        {"tilted plane 72^3",
         {72, 72, 72},
         {1, 1, 1},
         [=](const Vec3& p) { return dot(normal, p - middle); },
         [=](const Vec3&) { return normal; },
         0.0},
        {"sphere 72^3", {72, 72, 72}, {1, 1, 1}, round_f, round_g, 0.0},
        {"sphere 72x72x36 spacing 1,1,2.5", {72, 72, 36}, {1, 1, 2.5}, flat_f, flat_g, 0.0}};
    const std::vector<std::string> smoothers{"farid7", "farid5", "central+s2", "zucker-hummel"};
    std::printf("%-32s %6s %5s  %-18s", "field", "noise", "seed", "pick (est. / bias / measured)");
    for (const std::string& s : smoothers) std::printf("  %-24s", (s + " (bias / measured)").c_str());
    std::printf("\n");
    for (const Field& field : fields) {
        // Every field has slope 1 per physical unit, so noise of standard deviation r is relative
        // noise r (the finest spacing is 1 on every field).
        for (double r : {0.25, 0.5, 1.0, 1.5, 2.0, 3.0})
            for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
                const Case c = field_case(field, r, VoxelType::f32, seed, NoiseUnit::value);
                const AutoFilterChoice choice = choose_filter(c.volume, c.iso);
                std::vector<FilterSpec> fixed{parse_filter(choice.ranking[0].name)};
                std::vector<const AutoFilterCandidate*> rows{&choice.ranking[0]};
                for (const std::string& s : smoothers)
                    for (const auto& candidate : choice.ranking)
                        if (candidate.name == s) fixed.push_back(parse_filter(s)), rows.push_back(&candidate);
                FilterBenchmarkOptions opt;
                opt.repeat = 1;
                const FilterBenchmark b = benchmark_filters(c.volume, c.iso, fixed, c.truth, opt);
                char pick[96];
                std::snprintf(pick, sizeof pick, "%s (%.2f / %.2f / %.2f)", rows[0]->name.c_str(),
                              rows[0]->predicted_error, rows[0]->bias_error, b.rows[0].error->mean);
                std::printf("%-32s %6.2f %5llu  %-30s", field.name.c_str(), choice.relative_noise,
                            static_cast<unsigned long long>(seed), pick);
                for (std::size_t i = 1; i < rows.size(); ++i)
                    std::printf("  %8.2f / %-13.2f", rows[i]->bias_error, b.rows[i].error->mean);
                std::printf("\n");
                std::fflush(stdout);
            }
    }
    return 0;
}

// Every candidate's estimate next to its measured error, for one case of the table (by its index).
int run_explain(std::size_t index, std::uint64_t seed) {
    std::vector<Case> cases = all_cases(seed);
    if (index >= cases.size()) throw Error("there are " + std::to_string(cases.size()) + " cases");
    const Case c = std::move(cases[index]);
    const AutoFilterChoice choice = choose_filter(c.volume, c.iso);
    std::vector<FilterSpec> fixed;
    for (const auto& r : choice.ranking) fixed.push_back(parse_filter(r.name));
    FilterBenchmarkOptions opt;
    opt.repeat = 1;
    const FilterBenchmark b = benchmark_filters(c.volume, c.iso, fixed, c.truth, opt);
    std::printf(
        "%s: sigma %.4g (the added noise's %.4g; the residual estimate %.4g), relative noise %.3f, %zu vertices\n"
        "%-20s %9s %9s %9s %9s\n",
        c.name.c_str(), choice.sigma, c.sigma, choice.residual_sigma, choice.relative_noise, choice.vertices,
        "candidate", "estimate", "bias", "noise", "measured");
    for (std::size_t i = 0; i < fixed.size(); ++i)
        std::printf("%-20s %9.2f %9.2f %9.2f %9.2f\n", choice.ranking[i].name.c_str(),
                    choice.ranking[i].predicted_error, choice.ranking[i].bias_error, choice.ranking[i].noise_error,
                    b.rows[i].error->mean);
    // The vertices the estimate sampled, their positions, and the true |grad f| there.
    const std::vector<SurfaceVertex> vertices = sample_surface_vertices(c.volume, c.iso, kAutoFilterVertices);
    std::vector<Vec3> positions;
    std::vector<double> slopes;
    for (const SurfaceVertex& v : vertices) {
        Vec3 p = c.volume.position(double(v.i), double(v.j), double(v.k));
        p[static_cast<std::size_t>(v.axis)] += v.t * c.volume.spacing[static_cast<std::size_t>(v.axis)];
        const Vec3 g = c.truth(p);
        positions.push_back(p);
        slopes.push_back(std::sqrt(dot(g, g)));
    }
    std::printf("surface slope: the estimate's %.4g, the true median %.4g at the same vertices\n", choice.surface_slope,
                slopes.empty() ? 0.0 : median(slopes));
    // The selection's share of the noise along the edge (SelectionTable, in
    // libextract/src/gradient/risk/selection_table.hpp): each filter's measured mean squared error
    // along the edge and across it at those vertices (voxel units), against the unconditional noise
    // variance sigma^2 sum w^2 of its weights. Noise alone should give 1 across; bias adds to both,
    // so only noisy cases say something.
    if (choice.relative_noise > 0.1) {
        std::printf("noise at the vertices, measured / unconditional (along the edge, across):");
        const double s2 = choice.sigma * choice.sigma;
        for (const char* name : {"central", "farid7"}) {
            const GradientFilter f = make_filter(parse_filter(name));
            const GradientField field(c.volume, f);
            auto lag = [](const Kernel& k, int m) {
                double a = 0;
                for (int n = -k.radius(); n + m <= k.radius(); ++n) a += k.at(n) * k.at(n + m);
                return a;
            };
            const double h0 = lag(f.derivative, 0), h1 = lag(f.derivative, 1), q0 = lag(f.smoothing, 0),
                         q1 = lag(f.smoothing, 1);
            double along = 0, across = 0, along_unconditional = 0, across_unconditional = 0, angle = 0, rayleigh = 0;
            for (std::size_t n = 0; n < vertices.size(); ++n) {
                const SurfaceVertex& v = vertices[n];
                const Vec3 g = c.truth(positions[n]), gf = field.interpolate(positions[n]);
                {
                    const double gg = dot(g, g), cosine = dot(g, gf) / std::sqrt(gg * dot(gf, gf));
                    angle += std::acos(std::clamp(cosine, -1.0, 1.0));
                    const Vec3 e = gf - g;
                    const double par = dot(e, g) / std::sqrt(gg);
                    rayleigh += (dot(e, e) - par * par) / gg;
                }
                double err[3];
                for (int L = 0; L < 3; ++L) {
                    const std::size_t a = static_cast<std::size_t>((v.axis + L) % 3);
                    err[L] = (gf[a] - g[a]) * c.volume.spacing[a];
                }
                // Trilinear interpolation between the edge's two grid points mixes their weights.
                const double same = (1 - v.t) * (1 - v.t) + v.t * v.t, mixed = 2 * v.t * (1 - v.t);
                along += err[0] * err[0], across += 0.5 * (err[1] * err[1] + err[2] * err[2]);
                along_unconditional += s2 * (same * h0 + mixed * h1) * q0 * q0;
                across_unconditional += s2 * (same * q0 + mixed * q1) * h0 * q0;
            }
            // And the mean angle there against the Rayleigh mean of the measured perpendicular error,
            // sqrt(pi / 4 mean |e perp|^2 / |grad f|^2): where the two agree, the mean-angle table is
            // right and only the variance the estimate feeds it can be wrong.
            const double pi = std::numbers::pi, count = double(vertices.size());
            std::printf(" %s %.2f, %.2f (mean angle %.2f deg, Rayleigh mean of its perpendicular error %.2f);", name,
                        along / along_unconditional, across / across_unconditional, 180 / pi * angle / count,
                        180 / pi * std::sqrt(pi / 4 * rayleigh / count));
        }
        std::printf("\n");
    }
    return 0;
}

// CPU time of the whole process (user + system, every thread), seconds: steadier than wall time on
// a shared machine.
double process_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

int run_time(const std::string& spec, const std::string& iso_text, int repeat = 0) {
    Volume volume;
    double iso = 0;
    if (is_sample_spec(spec)) {
        Sample s = make_sample(parse_sample_spec(spec));
        volume = std::move(s.volume);
        iso = s.iso;
    } else {
        volume = read_volume(spec);
        iso = otsu_threshold(volume, 256, spec);
    }
    if (!iso_text.empty()) iso = std::stod(iso_text);
    if (repeat > 0) {
        for (int r = 0; r < repeat; ++r) std::printf("%s\n", choose_filter(volume, iso).name.c_str());
        return 0;
    }
    std::vector<double> choose, extract, choose_cpu, extract_cpu, range, noise, sampling, risks;
    AutoFilterChoice c;
    std::size_t vertices = 0;
    for (int r = 0; r < 5; ++r) {
        const Timer t;
        const double t_cpu = process_cpu_seconds();
        c = choose_filter(volume, iso);
        choose.push_back(t.seconds());
        if (r == 0)
            std::printf("first choice %.3f s (range %.3f, noise %.3f, vertices %.3f, risks %.3f)\n", choose[0],
                        c.timings.range, c.timings.noise, c.timings.vertices, c.timings.risks);
        choose_cpu.push_back(process_cpu_seconds() - t_cpu);
        range.push_back(c.timings.range), noise.push_back(c.timings.noise);
        sampling.push_back(c.timings.vertices), risks.push_back(c.timings.risks);
        const Timer e;
        const double e_cpu = process_cpu_seconds();
        const GradientField field(volume, make_filter(c.spec));
        const TriangleMesh mesh = marching_cubes(volume, iso, field);
        extract.push_back(e.seconds());
        extract_cpu.push_back(process_cpu_seconds() - e_cpu);
        vertices = mesh.positions.size();
    }
    std::printf(
        "%s iso %g: auto chose %s; median of 5: choice %.3f s wall / %.3f s CPU, extraction %.3f s wall / %.3f s "
        "CPU (%zu vertices): ratio %.2f wall, %.2f CPU\n  choice stages (wall): range %.3f, noise %.3f, "
        "vertices %.3f, risks %.3f s\n",
        spec.c_str(), iso, c.name.c_str(), median(choose), median(choose_cpu), median(extract), median(extract_cpu),
        vertices, median(choose) / median(extract), median(choose_cpu) / median(extract_cpu), median(range),
        median(noise), median(sampling), median(risks));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::vector<std::string> a(argv + 1, argv + argc);
        if (!a.empty() && a[0] == "cases" && a.size() <= 2) return run_cases(a.size() == 2 ? a[1] : "", 0, SIZE_MAX);
        if ((a.size() == 4 || a.size() == 5) && a[0] == "cases")
            return run_cases(a[1], std::stoul(a[2]), std::stoul(a[3]), a.size() == 5 ? std::stoull(a[4]) : 7);
        if ((a.size() == 1 || a.size() == 2) && a[0] == "sweep")
            return run_sweep(a.size() == 2 ? std::stoull(a[1]) : 3);
        if ((a.size() == 2 || a.size() == 3) && a[0] == "explain")
            return run_explain(std::stoul(a[1]), a.size() == 3 ? std::stoull(a[2]) : 7);
        if (!a.empty() && a[0] == "time" && (a.size() == 2 || a.size() == 3))
            return run_time(a[1], a.size() == 3 ? a[2] : "");
        if (!a.empty() && a[0] == "repeat" && (a.size() == 3 || a.size() == 4))
            return run_time(a[2], a.size() == 4 ? a[3] : "", std::max(1, std::stoi(a[1])));
        std::cerr << "usage: evaluate_auto_filter cases [OUT.md [FIRST LAST [SEED]]]\n"
                     "       evaluate_auto_filter time VOLUME [ISO]\n"
                     "       evaluate_auto_filter repeat N VOLUME [ISO]\n"
                     "       evaluate_auto_filter explain CASE [SEED]\n"
                     "       evaluate_auto_filter sweep [SEEDS]\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "evaluate_auto_filter: " << e.what() << '\n';
        return 1;
    }
}
