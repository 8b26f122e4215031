// The uncertainty of a fitted ring model's predicted equilibrium height (the exact periodic
// state of SolveRingEquilibrium), propagated from its fit's parameter covariance by the delta
// method: σ_z² = J C Jᵀ, C_ij = ρ_ij σ_i σ_j over the fitted parameters the ring model
// carries (sensor parameters do not move the height), J the central difference of z0 with
// respect to each, with a step of its own σ_i.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "reports/result_file.h"
#include "ring/ring_model.h"

namespace maglev::reports {

// The fitted parameters a ring model carries, with their covariance.
struct RingFitCovariance {
  std::vector<std::string> names;
  std::vector<int> slots;            // RingParameter of each
  Eigen::VectorXd sigma;             // standard errors, SI
  Eigen::MatrixXd covariance;        // ρ_ij σ_i σ_j
  std::vector<std::string> omitted;  // free ring parameters without a standard error (at a bound,
                                     // not identifiable): their uncertainty is not counted
};

// Of `fit` (an identify or semi-empirical result) for `fitted`, the model
// WithFittedRingParameters made of it; nullopt when no carried parameter has a standard error.
std::optional<RingFitCovariance> RingCovariance(const ResultFile& fit, const RingModel& fitted);

struct HeightPrediction {
  double z = NAN;               // m, periodic equilibrium height; NaN when it has none
  std::optional<double> sigma;  // m, propagated standard error; nullopt without a covariance, or
                                // where a perturbed model has no equilibrium
};

// The equilibrium height of `fitted` at `V_rms` (V) with its propagated standard error.
HeightPrediction PredictHeight(const RingModel& fitted, const std::optional<RingFitCovariance>& covariance,
                               double V_rms);

}  // namespace maglev::reports
