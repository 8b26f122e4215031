// Turning tables into plot series: CSV columns at the rows where both are sampled, linear
// interpolation onto another series' abscissae, and thinning for drawing.
#pragma once

#include <string>
#include <vector>

#include "io/csv.h"
#include "reports/plot.h"

namespace maglev::reports {

// (x, y) at the rows where both columns have a value. InputError if either column is absent.
void ColumnPairs(const CsvTable& table, const std::string& x, const std::string& y,
                 std::vector<double>* xs, std::vector<double>* ys);

// y(x) linearly interpolated at `at` (x strictly increasing); NaN outside [x.front(), x.back()].
std::vector<double> Interpolate(const std::vector<double>& x, const std::vector<double>& y,
                                const std::vector<double>& at);

// Keeps every k-th point so that at most `max_points` remain (k = ceil(size / max_points));
// returns k. Drawing 12 000 samples as SVG markers would make the report heavy for no gain.
size_t Thin(Series* series, size_t max_points);

}  // namespace maglev::reports
