#include "reports/height_uncertainty.h"

#include <cmath>

#include "common/errors.h"
#include "reports/rig_models.h"
#include "ring/ring_equilibrium.h"

namespace maglev::reports {
namespace {

// The periodic equilibrium height, NaN when there is none or the solver fails.
double Height(const RingModel& model, double V_rms) {
  try {
    return SolveRingEquilibrium(model, V_rms).z0_periodic.value_or(NAN);
  } catch (const SolverError&) {
    return NAN;
  } catch (const InputError&) {  // a perturbed parameter left the physical range
    return NAN;
  }
}

}  // namespace

std::optional<RingFitCovariance> RingCovariance(const ResultFile& fit, const RingModel& fitted) {
  const FitReport& f = fit.doc.fit;
  RingFitCovariance c;
  std::vector<int> index;  // into f.correlation_names
  for (const FitParameter& p : f.parameters) {
    if (p.fixed) continue;
    const std::optional<int> slot = FittedRingSlot(fitted, fit, p.name);
    if (!slot) continue;
    int k = -1;
    for (size_t j = 0; j < f.correlation_names.size(); ++j)
      if (f.correlation_names[j] == p.name) k = static_cast<int>(j);
    if (!p.std_error || !(*p.std_error > 0.0) || k < 0 || !std::isfinite(f.correlation(k, k))) {
      c.omitted.push_back(p.name);
      continue;
    }
    c.names.push_back(p.name);
    c.slots.push_back(*slot);
    index.push_back(k);
  }
  const Eigen::Index n = static_cast<Eigen::Index>(c.names.size());
  if (n == 0) return std::nullopt;
  c.sigma.resize(n);
  c.covariance.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) c.sigma[i] = *f.Parameter(c.names[i]).std_error;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const double rho = f.correlation(index[i], index[j]);
      c.covariance(i, j) = (std::isfinite(rho) ? rho : 0.0) * c.sigma[i] * c.sigma[j];
    }
  return c;
}

HeightPrediction PredictHeight(const RingModel& fitted, const std::optional<RingFitCovariance>& covariance,
                               double V_rms) {
  HeightPrediction out;
  out.z = Height(fitted, V_rms);
  if (!covariance || !std::isfinite(out.z)) return out;
  const RingFitCovariance& c = *covariance;
  Eigen::VectorXd jacobian(c.sigma.size());  // m per unit of each parameter
  for (Eigen::Index i = 0; i < c.sigma.size(); ++i) {
    // A step of σ_i (the scale the covariance spans), at most half the value so the model
    // stays physical; halved up to 4 times where a perturbed model has no equilibrium.
    const double value = fitted.parameters[c.slots[i]];
    double h = std::min(c.sigma[i], 0.5 * std::fabs(value));
    double slope = NAN;
    for (int attempt = 0; attempt < 5 && !std::isfinite(slope); ++attempt, h *= 0.5) {
      RingModel up = fitted, down = fitted;
      up.parameters[c.slots[i]] = value + h;
      down.parameters[c.slots[i]] = value - h;
      slope = (Height(up, V_rms) - Height(down, V_rms)) / (2.0 * h);
    }
    if (!std::isfinite(slope)) return out;
    jacobian[i] = slope;
  }
  const double variance = jacobian.dot(c.covariance * jacobian);
  if (std::isfinite(variance) && variance >= 0.0) out.sigma = std::sqrt(variance);
  return out;
}

}  // namespace maglev::reports
