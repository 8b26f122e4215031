#include "reports/series_data.h"

#include <algorithm>
#include <cmath>

namespace maglev::reports {

void ColumnPairs(const CsvTable& table, const std::string& x, const std::string& y,
                 std::vector<double>* xs, std::vector<double>* ys) {
  const size_t cx = table.Require(x), cy = table.Require(y);
  xs->clear();
  ys->clear();
  for (size_t r = 0; r < table.rows(); ++r) {
    if (!table.present[cx][r] || !table.present[cy][r]) continue;
    xs->push_back(table.columns[cx][r]);
    ys->push_back(table.columns[cy][r]);
  }
}

std::vector<double> Interpolate(const std::vector<double>& x, const std::vector<double>& y,
                                const std::vector<double>& at) {
  std::vector<double> out(at.size(), NAN);
  if (x.size() < 2) return out;
  for (size_t k = 0; k < at.size(); ++k) {
    const double a = at[k];
    if (!(a >= x.front() && a <= x.back())) continue;
    const size_t hi = std::max<size_t>(
        1, static_cast<size_t>(std::upper_bound(x.begin(), x.end(), a) - x.begin()));
    const size_t i = std::min(hi, x.size() - 1);
    const double w = (a - x[i - 1]) / (x[i] - x[i - 1]);
    out[k] = y[i - 1] + w * (y[i] - y[i - 1]);
  }
  return out;
}

size_t Thin(Series* s, size_t max_points) {
  const size_t n = std::min(s->x.size(), s->y.size());
  const size_t k = std::max<size_t>(1, (n + max_points - 1) / max_points);
  if (k == 1) return 1;
  Series out;
  for (size_t i = 0; i < n; i += k) {
    out.x.push_back(s->x[i]);
    out.y.push_back(s->y[i]);
  }
  s->x = std::move(out.x);
  s->y = std::move(out.y);
  return k;
}

}  // namespace maglev::reports
