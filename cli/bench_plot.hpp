#pragma once
// Presentation of `isokit bench` results: the aligned text table, CSV and the SVG scatter plot of
// mean angular error against time with the Pareto front drawn through its members.
#include <string>

#include "isokit/metrics/filter_benchmark.hpp"

namespace isokit::cli {

std::string bench_table(const FilterBenchmark& b);
std::string bench_csv(const FilterBenchmark& b);
// Needs errors (a volume with a known gradient); rows without one are left out.
std::string bench_svg(const FilterBenchmark& b, const std::string& title);

}  // namespace isokit::cli
