#pragma once
// Otsu's method (N. Otsu, "A threshold selection method from gray-level histograms", 1979): the
// threshold that splits a histogram into two classes of maximal between-class variance. isokit
// uses it to suggest an iso value that separates an object from its background.
#include "isokit/histogram.hpp"
#include "isokit/volume.hpp"

namespace isokit {

// The threshold as a value: the upper edge of the last bin of the lower class. Where several
// splits reach the same maximal variance (empty bins between two peaks), the middle one is taken.
// A histogram with fewer than two non-empty bins gives the centre of its only occupied bin.
double otsu_threshold(const Histogram& histogram);

// Otsu's threshold of the volume's values (value_histogram with `max_bins`).
double otsu_threshold(const Volume& volume, std::size_t max_bins = 256, std::string_view what = "volume");

}  // namespace isokit
