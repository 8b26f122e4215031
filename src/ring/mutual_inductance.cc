#include "ring/mutual_inductance.h"

#include <algorithm>
#include <stdexcept>

namespace maglev {

MzCurve MzCurve::Hermite(std::vector<double> z, std::vector<double> m, std::vector<double> dm) {
  if (z.size() < 2 || m.size() != z.size() || dm.size() != z.size())
    throw std::invalid_argument("MzCurve needs >= 2 nodes with matching values");
  for (size_t i = 1; i < z.size(); ++i)
    if (!(z[i] > z[i - 1])) throw std::invalid_argument("MzCurve nodes must increase");
  MzCurve c;
  c.z_ = std::move(z);
  c.m_ = std::move(m);
  c.dm_ = std::move(dm);
  return c;
}

MzCurve MzCurve::Monotone(std::vector<double> z, std::vector<double> m) {
  const size_t n = z.size();
  if (n < 2 || m.size() != n) throw std::invalid_argument("MzCurve needs >= 2 nodes");
  // Fritsch & Carlson (1980): secants, three-point slopes, then limit to keep monotonicity.
  std::vector<double> secant(n - 1), slope(n);
  for (size_t i = 0; i + 1 < n; ++i) secant[i] = (m[i + 1] - m[i]) / (z[i + 1] - z[i]);
  slope[0] = secant[0];
  slope[n - 1] = secant[n - 2];
  for (size_t i = 1; i + 1 < n; ++i)
    slope[i] = secant[i - 1] * secant[i] <= 0.0 ? 0.0 : 0.5 * (secant[i - 1] + secant[i]);
  for (size_t i = 0; i + 1 < n; ++i) {
    if (secant[i] == 0.0) {
      slope[i] = slope[i + 1] = 0.0;
      continue;
    }
    const double a = slope[i] / secant[i], b = slope[i + 1] / secant[i];
    const double r = a * a + b * b;
    if (r > 9.0) {
      const double tau = 3.0 / std::sqrt(r);
      slope[i] = tau * a * secant[i];
      slope[i + 1] = tau * b * secant[i];
    }
  }
  return Hermite(std::move(z), std::move(m), std::move(slope));
}

double MzCurve::MaxM() const { return *std::max_element(m_.begin(), m_.end()); }

void MzCurve::Evaluate(double z, double* m, double* dm, double* d2m) const {
  z = std::clamp(z, z_.front(), z_.back());
  size_t i = static_cast<size_t>(std::upper_bound(z_.begin(), z_.end(), z) - z_.begin());
  i = std::clamp<size_t>(i, 1, z_.size() - 1) - 1;
  const double h = z_[i + 1] - z_[i];
  const double s = (z - z_[i]) / h;
  const double y0 = m_[i], y1 = m_[i + 1], d0 = dm_[i] * h, d1 = dm_[i + 1] * h;
  // Cubic Hermite basis on s in [0, 1].
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
  const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
  *m = h00 * y0 + h10 * d0 + h01 * y1 + h11 * d1;
  const double dh00 = 6 * s * s - 6 * s, dh10 = 3 * s * s - 4 * s + 1;
  const double dh01 = -6 * s * s + 6 * s, dh11 = 3 * s * s - 2 * s;
  *dm = (dh00 * y0 + dh10 * d0 + dh01 * y1 + dh11 * d1) / h;
  const double ddh00 = 12 * s - 6, ddh10 = 6 * s - 4, ddh01 = -12 * s + 6, ddh11 = 6 * s - 2;
  *d2m = (ddh00 * y0 + ddh10 * d0 + ddh01 * y1 + ddh11 * d1) / (h * h);
}

const char* MzKindName(MzKind kind) {
  switch (kind) {
    case MzKind::kExponential: return "exponential";
    case MzKind::kSemiEmpirical: return "semi_empirical";
    case MzKind::kTable: return "table";
    case MzKind::kGeometry: return "geometry";
  }
  return "?";
}

std::vector<std::string> MzParameterNames(MzKind kind) {
  switch (kind) {
    case MzKind::kExponential: return {"alpha1", "alpha2", "beta1", "beta2"};
    case MzKind::kSemiEmpirical: return {"gamma", "delta"};
    default: return {};
  }
}

double MzSecondDerivative(const MzModel& model, const RingParameters<double>& p, double omega,
                          double z) {
  switch (model.kind) {
    case MzKind::kExponential:
      return p[kMz0] * p[kMz2] * p[kMz2] * std::exp(-p[kMz2] * z) +
             p[kMz1] * p[kMz3] * p[kMz3] * std::exp(-p[kMz3] * z);
    case MzKind::kSemiEmpirical: {
      // M ∝ u^(-1/2), u = γ|z| + δ  ⇒  M'' = (3/4) M γ² / u².
      const double u = p[kMz0] * std::fabs(z) + p[kMz1];
      const double m = EvaluateMz(model, p, omega, z).M;
      return 0.75 * m * p[kMz0] * p[kMz0] / (u * u);
    }
    case MzKind::kTable:
    case MzKind::kGeometry: {
      double m = 0.0, dm = 0.0, d2m = 0.0;
      model.curve->Evaluate(z, &m, &dm, &d2m);
      return d2m;
    }
  }
  return 0.0;
}

}  // namespace maglev
