#include "identify/missing_channels.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "identify/uncertainty.h"

namespace maglev::identify {
namespace {

Eigen::MatrixXd ToMatrix(const std::vector<double>& rows, size_t P) {
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const auto n = static_cast<Eigen::Index>(P ? rows.size() / P : 0);
  return Eigen::MatrixXd(Eigen::Map<const RowMajor>(rows.data(), n, static_cast<Eigen::Index>(P)));
}

}  // namespace

MissingChannelCheck::MissingChannelCheck(size_t P, std::vector<UnmeasuredChannel> missing)
    : P_(P), missing_(std::move(missing)), candidate_(missing_.size()) {}

void MissingChannelCheck::AddMeasured(size_t samples, double sigma,
                                      const std::function<const double*(size_t k)>& row) {
  if (!Needed()) return;
  for (size_t k = 0; P_ > 0 && k < samples; ++k) {
    if (samples >= 4000 && k % 4 != 0) continue;  // a thinned copy suffices for the rank
    const double* s = row(k);
    for (size_t j = 0; j < P_; ++j) measured_.push_back(s[j] / sigma);
  }
}

void MissingChannelCheck::AddMissing(size_t c, size_t rows,
                                     const std::function<double(size_t r)>& value,
                                     const std::function<const double*(size_t r)>& row) {
  double peak = 0.0;
  for (size_t r = 0; r < rows; ++r) peak = std::max(peak, std::fabs(value(r)));
  const double weight = peak > 0.0 ? 100.0 / peak : 1.0;  // noise 1 % of the peak
  for (size_t r = 0; P_ > 0 && r < rows; r += 8) {
    const double* s = row(r);
    for (size_t j = 0; j < P_; ++j) candidate_[c].push_back(s[j] * weight);
  }
}

std::vector<std::string> MissingChannelCheck::Resolving(double rank_tolerance) const {
  if (!Needed()) return {};
  const size_t null_now = NullDirections(ToMatrix(measured_, P_), rank_tolerance).size();
  std::vector<std::string> resolving;
  for (size_t c = 0; c < missing_.size() && null_now > 0; ++c) {
    std::vector<double> rows = measured_;
    rows.insert(rows.end(), candidate_[c].begin(), candidate_[c].end());
    if (NullDirections(ToMatrix(rows, P_), rank_tolerance).size() < null_now)
      resolving.push_back(missing_[c].name);
  }
  return resolving;
}

std::string MissingChannelCheck::Remedy(const std::vector<std::string>& resolving) const {
  std::string channels;
  if (!resolving.empty()) {
    for (const std::string& c : resolving) channels += (channels.empty() ? "" : " or ") + c;
    return "; or also measure " + channels +
           " (a simulated check at the optimum shows it would remove the rank deficiency)";
  }
  for (const UnmeasuredChannel& c : missing_) channels += (channels.empty() ? "" : ", ") + c.name;
  return missing_.empty() ? "" : "; or also measure " + channels;
}

}  // namespace maglev::identify
