// Calibrates and validates the model behind `--gradient auto` (isokit/gradient/auto_filter.hpp).
//
//   calibrate_auto_filter measure calibration|validation OUT.csv
//       builds the samples of that set at their noise levels, estimates noise and detail from the
//       voxels (estimate_noise, exactly what `auto` sees), and measures the mean angular error of
//       the marching-cubes vertex normals of every filter of the family (plus the fixed peers).
//   calibrate_auto_filter fit CALIBRATION.csv OUT.cpp
//       fits, per filter, tan^2(E[mean error]) = c0 + c_detail detail^2 + c_noise relative_noise^2 by
//       non-negative least squares on relative residuals (a 1-degree miss matters on clean data as
//       much as a 10-degree one on noisy data), and writes the model table.
//   calibrate_auto_filter validate VALIDATION.csv OUT.md
//       on held-out samples/sizes/seeds/noise levels: what `auto` picks with the compiled-in model,
//       its measured error, and the average of every fixed choice over the same cases.
//
// The two sets share no (size, seed, noise level) case: the held-out set uses other grid sizes,
// another seed and noise levels between and beyond the calibrated ones.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "isokit/atomic_file.hpp"
#include "isokit/error.hpp"
#include "isokit/gradient/auto_filter.hpp"
#include "isokit/gradient/noise_estimate.hpp"
#include "isokit/metrics/filter_benchmark.hpp"
#include "isokit/samples/sample.hpp"

using namespace isokit;

namespace {

struct Case {
    std::string volume;
    double noise;
    std::uint64_t seed;
};

std::vector<Case> cases(const std::string& set) {
    std::vector<Case> out;
    if (set == "calibration") {
        for (const char* v : {"sample:sphere:64x64x64", "sample:torus:128x128x64", "sample:marschner-lobb:64x64x64"})
            for (double n : {0.0, 0.005, 0.02, 0.05, 0.1}) out.push_back({v, n, 1});
    } else if (set == "validation") {
        for (const char* v : {"sample:sphere:80x80x80", "sample:torus:160x160x80", "sample:marschner-lobb:48x48x48",
                              "sample:marschner-lobb:80x80x80"})
            for (double n : {0.0, 0.01, 0.03, 0.07}) out.push_back({v, n, 7});
    } else {
        throw Error("set must be calibration or validation, got '" + set + "'");
    }
    return out;
}

// The family `auto` chooses from: Goss taps x alpha along the axis, Gaussian sigma across it.
// Listed cheapest first (choose_filter breaks ties toward earlier entries).
std::vector<std::string> family() {
    std::vector<std::string> f;
    for (double s : {0.0, 0.5, 0.8, 1.2, 1.6})
        for (int taps : {5, 7, 9, 11})
            for (double alpha : {0.0, 2.0, 4.0, 8.0, 16.0}) {
                if (alpha == 0 && ((taps - 1) / 2) % 2 == 0) continue;  // not normalisable
                FilterSpec spec;
                spec.kind = FilterKind::goss;
                spec.taps = taps;
                spec.alpha = alpha;
                spec.cross_sigma = s;
                f.push_back(filter_name(spec));
            }
    return f;
}

const std::vector<std::string> kPeers{"central", "sobel", "zucker-hummel", "farid5", "farid7"};

std::vector<std::string> split(const std::string& line, char sep) {
    std::vector<std::string> out;
    std::stringstream s(line);
    std::string item;
    while (std::getline(s, item, sep)) out.push_back(item);
    return out;
}

struct Row {
    std::string set, volume, filter;
    double noise = 0;
    std::uint64_t seed = 0;
    NoiseEstimate est;
    double mean = 0;
};

std::vector<Row> read_csv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(path + ": cannot open");
    std::string line;
    std::getline(in, line);
    const auto head = split(line, ',');
    auto col = [&](const char* name) {
        const auto it = std::find(head.begin(), head.end(), name);
        if (it == head.end()) throw Error(path + ": no column '" + name + "'");
        return static_cast<std::size_t>(it - head.begin());
    };
    const std::size_t cset = col("set"), cvol = col("volume"), cnoise = col("noise"), cseed = col("seed"),
                      csig = col("sigma"), cfrac = col("sigma_fraction"), cslope = col("surface_slope"),
                      crel = col("relative_noise"), cdet = col("detail"), cf = col("filter"), cmean = col("mean");
    std::vector<Row> rows;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        const auto f = split(line, ',');
        Row r;
        r.set = f.at(cset);
        r.volume = f.at(cvol);
        r.noise = std::stod(f.at(cnoise));
        r.seed = std::stoull(f.at(cseed));
        r.est.sigma = std::stod(f.at(csig));
        r.est.sigma_fraction = std::stod(f.at(cfrac));
        r.est.surface_slope = std::stod(f.at(cslope));
        r.est.relative_noise = std::stod(f.at(crel));
        r.est.detail = std::stod(f.at(cdet));
        r.est.crossings = 1;
        r.filter = f.at(cf);
        r.mean = std::stod(f.at(cmean));
        rows.push_back(r);
    }
    return rows;
}

int measure(const std::string& set, const std::string& out_path) {
    std::vector<FilterSpec> filters;
    for (const auto& n : family()) filters.push_back(parse_filter(n));
    for (const auto& n : kPeers) filters.push_back(parse_filter(n));
    std::ostringstream csv;
    csv << "set,volume,noise,seed,sigma,sigma_fraction,surface_slope,relative_noise,detail,filter,vertices,mean,rms,"
           "p95,max\n";
    for (const Case& c : cases(set)) {
        SampleSpec spec = parse_sample_spec(c.volume);
        spec.noise = c.noise;
        spec.seed = c.seed;
        const Sample s = make_sample(spec);
        const NoiseEstimate e = estimate_noise(s.volume, s.iso);
        std::fprintf(stderr, "%s noise %g: sigma %.4g (%.2f %%), relative noise %.4f, detail %.4f\n", c.volume.c_str(),
                     c.noise, e.sigma, 100 * e.sigma_fraction, e.relative_noise, e.detail);
        FilterBenchmarkOptions opt;
        opt.repeat = 1;
        const FilterBenchmark b = benchmark_filters(s.volume, s.iso, filters, s.truth.gradient, opt);
        char buf[512];
        for (const auto& r : b.rows) {
            std::snprintf(buf, sizeof buf, "%s,%s,%g,%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%s,%zu,%.6f,%.6f,%.6f,%.6f\n",
                          set.c_str(), c.volume.c_str(), c.noise, static_cast<unsigned long long>(c.seed), e.sigma,
                          e.sigma_fraction, e.surface_slope, e.relative_noise, e.detail, r.name.c_str(), r.vertices,
                          r.error->mean, r.error->rms, r.error->p95, r.error->max);
            csv << buf;
        }
    }
    write_file_atomically(out_path, csv.str());
    return 0;
}

// Least squares on a subset of the three coefficients (normal equations, Gaussian elimination).
bool solve_subset(const std::vector<std::array<double, 3>>& a, const std::vector<double>& b,
                  const std::vector<double>& w, unsigned mask, std::array<double, 3>& x) {
    std::vector<int> idx;
    for (int k = 0; k < 3; ++k)
        if (mask & (1u << k)) idx.push_back(k);
    const std::size_t n = idx.size();
    double m[3][4] = {};
    for (std::size_t r = 0; r < a.size(); ++r)
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = 0; j < n; ++j) m[i][j] += w[r] * a[r][idx[i]] * a[r][idx[j]];
            m[i][3] += w[r] * a[r][idx[i]] * b[r];
        }
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t p = i;
        for (std::size_t q = i + 1; q < n; ++q)
            if (std::abs(m[q][i]) > std::abs(m[p][i])) p = q;
        if (std::abs(m[p][i]) < 1e-300) return false;
        for (int c = 0; c < 4; ++c) std::swap(m[i][c], m[p][c]);
        for (std::size_t q = 0; q < n; ++q) {
            if (q == i) continue;
            const double f = m[q][i] / m[i][i];
            for (int c = 0; c < 4; ++c) m[q][c] -= f * m[i][c];
        }
    }
    x = {0, 0, 0};
    for (std::size_t i = 0; i < n; ++i) x[idx[i]] = m[i][3] / m[i][i];
    return true;
}

// Non-negative least squares for three unknowns: the best of the subsets whose solution is >= 0.
std::array<double, 3> nnls3(const std::vector<std::array<double, 3>>& a, const std::vector<double>& b,
                            const std::vector<double>& w, double& residual) {
    std::array<double, 3> best{0, 0, 0};
    residual = INFINITY;
    for (unsigned mask = 1; mask < 8; ++mask) {
        std::array<double, 3> x;
        if (!solve_subset(a, b, w, mask, x)) continue;
        if (x[0] < 0 || x[1] < 0 || x[2] < 0) continue;
        double res = 0;
        for (std::size_t r = 0; r < a.size(); ++r) {
            const double p = x[0] * a[r][0] + x[1] * a[r][1] + x[2] * a[r][2];
            res += w[r] * (p - b[r]) * (p - b[r]);
        }
        if (res < residual) residual = res, best = x;
    }
    return best;
}

int fit(const std::string& in_path, const std::string& out_path) {
    const auto rows = read_csv(in_path);
    std::map<std::string, std::vector<const Row*>> by_filter;
    for (const auto& r : rows)
        if (r.set == "calibration") by_filter[r.filter].push_back(&r);
    std::ostringstream src;
    src << "// Generated by tests/bench/calibrate_auto_filter.cpp (fit) from bench/calibration/calibration.csv:\n"
           "// per filter, tan^2(E[mean error]) = c0 + c_detail detail^2 + c_noise relative_noise^2, non-negative\n"
           "// least squares on relative residuals. Do not edit; re-run the calibration.\n"
           "#include \"isokit/gradient/auto_filter.hpp\"\n\nnamespace isokit {\n\nnamespace {\n"
           "// filter, c0, c_detail, c_noise; RMS relative residual of the fit in the trailing comment.\n"
           "constexpr AutoFilterModelEntry kModel[] = {\n";
    char buf[256];
    for (const auto& name : family()) {  // family order: cheapest first
        const auto it = by_filter.find(name);
        if (it == by_filter.end()) throw Error(in_path + ": no calibration rows for " + name);
        std::vector<std::array<double, 3>> a;
        std::vector<double> b, w;
        for (const Row* r : it->second) {
            a.push_back({1.0, r->est.detail * r->est.detail, r->est.relative_noise * r->est.relative_noise});
            // tan^2 of the measured mean error, the angle kept below 85 degrees where tan explodes.
            const double t = std::tan(std::min(r->mean, 85.0) * std::numbers::pi / 180.0);
            b.push_back(t * t);
            w.push_back(1.0 / std::max(1e-10, t * t * t * t));
        }
        double res = 0;
        const auto x = nnls3(a, b, w, res);
        std::snprintf(buf, sizeof buf, "    {\"%s\", %.6g, %.6g, %.6g},  // %.3f\n", name.c_str(), x[0], x[1], x[2],
                      std::sqrt(res / double(a.size())));
        src << buf;
    }
    src << "};\n}  // namespace\n\nstd::span<const AutoFilterModelEntry> auto_filter_model() { return kModel; }\n\n"
           "}  // namespace isokit\n";
    write_file_atomically(out_path, src.str());
    return 0;
}

int validate(const std::string& in_path, const std::string& out_path) {
    const auto rows = read_csv(in_path);
    // case key -> filter -> measured mean error
    std::map<std::string, std::map<std::string, double>> err;
    std::map<std::string, NoiseEstimate> est;
    std::vector<std::string> order;
    for (const auto& r : rows) {
        char key[256];
        std::snprintf(key, sizeof key, "%s noise %g", r.volume.c_str(), r.noise);
        if (!err.count(key)) order.push_back(key);
        err[key][r.filter] = r.mean;
        est[key] = r.est;
    }
    std::ostringstream md;
    md << "| held-out case | relative noise (vox) | detail (rad) | auto picks | auto error | best fixed | "
          "best error | goss:4:7 | central | sobel |\n|---|---|---|---|---|---|---|---|---|---|\n";
    std::map<std::string, double> sum_fixed;
    double sum_auto = 0;
    int losses = 0;
    char buf[512];
    for (const auto& key : order) {
        const auto& e = err[key];
        const AutoFilterChoice c = choose_filter(est[key]);
        const auto it = e.find(c.name);
        if (it == e.end()) throw Error("validation data lack the chosen filter " + c.name);
        const double auto_err = it->second;
        sum_auto += auto_err;
        std::string best;
        double best_err = INFINITY;
        for (const auto& [f, v] : e) {
            sum_fixed[f] += v;
            if (v < best_err) best_err = v, best = f;
        }
        if (auto_err > best_err * 1.05) ++losses;
        std::snprintf(buf, sizeof buf, "| %s | %.3f | %.3f | %s | %.2f | %s | %.2f | %.2f | %.2f | %.2f |\n",
                      key.c_str(), est[key].relative_noise, est[key].detail, c.name.c_str(), auto_err, best.c_str(),
                      best_err, e.at("goss:4:7"), e.at("central"), e.at("sobel"));
        md << buf;
    }
    const double n = double(order.size());
    std::vector<std::pair<double, std::string>> avg;
    for (const auto& [f, s] : sum_fixed) avg.push_back({s / n, f});
    std::sort(avg.begin(), avg.end());
    std::snprintf(
        buf, sizeof buf,
        "\nAverage mean error over the %zu held-out cases: **auto %.2f deg**. Auto is more than 5 %% worse "
        "than the best fixed filter of that case in %d of them.\n\n| fixed filter (best 10 of %zu, and peers) "
        "| average error | auto better by |\n|---|---|---|\n",
        order.size(), sum_auto / n, losses, avg.size());
    md << buf;
    int beaten_by = 0;
    for (std::size_t i = 0; i < avg.size(); ++i) {
        const bool peer =
            std::find(kPeers.begin(), kPeers.end(), avg[i].second) != kPeers.end() || avg[i].second == "goss:4:7";
        if (avg[i].first < sum_auto / n) ++beaten_by;
        if (i < 10 || peer) {
            std::snprintf(buf, sizeof buf, "| %s | %.2f | %.2f |\n", avg[i].second.c_str(), avg[i].first,
                          avg[i].first - sum_auto / n);
            md << buf;
        }
    }
    std::snprintf(buf, sizeof buf, "\nFixed filters with a lower average than auto: %d.\n", beaten_by);
    md << buf;
    write_file_atomically(out_path, md.str());
    std::cout << md.str();
    return beaten_by == 0 ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::vector<std::string> a(argv + 1, argv + argc);
        if (a.size() == 3 && a[0] == "measure") return measure(a[1], a[2]);
        if (a.size() == 3 && a[0] == "fit") return fit(a[1], a[2]);
        if (a.size() == 3 && a[0] == "validate") return validate(a[1], a[2]);
        std::cerr << "usage: calibrate_auto_filter measure calibration|validation OUT.csv\n"
                     "       calibrate_auto_filter fit CALIBRATION.csv OUT.cpp\n"
                     "       calibrate_auto_filter validate VALIDATION.csv OUT.md\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "calibrate_auto_filter: " << e.what() << '\n';
        return 1;
    }
}
