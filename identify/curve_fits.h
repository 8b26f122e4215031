// Curve fits with Ceres (all in curve_fits.cc):
//   exponential     M(z) = α1 e^(−β1 z) + α2 e^(−β2 z)            (seed 000, eq 12)
//   semi_empirical  V_rms = γ z + δ from equilibrium heights       (seed 000, eq 50, §5.2)
//   inductance_gap  L(x) = L_inf + k1 / (x + k2)                    (seed 003, eq 5)
// Each derives its own starting point from the data, keeps positive parameters positive by
// a log parametrisation, and returns a FitReport with standard errors from the residual
// variance (the data carry no noise level of their own). A fit that does not converge throws
// SolverError with Ceres's reason; unusable data throw InputError naming the source.
#pragma once

#include <string>
#include <vector>

#include "results/fit_report.h"

namespace maglev::identify {

struct CurveFitOptions {
  int max_iterations = 200;
  // Ceres: stop when |Δcost| < function_tolerance · cost, or the step is below
  // parameter_tolerance · (|θ| + parameter_tolerance), or max|projected gradient| below
  // gradient_tolerance (residuals are scaled to O(1)).
  double function_tolerance = 1e-12;
  double parameter_tolerance = 1e-12;
  double gradient_tolerance = 1e-14;
  std::string Validate() const;  // reason, or "" if usable
};

// Points of a curve y(x) and where they came from (for messages and statistics).
struct CurveData {
  std::string source;  // file name
  std::vector<double> x, y;
  std::vector<int> lines;  // file line of each point, for messages (may be empty)
};

// Eq 12 fitted to z [m], M [H] with relative residuals (M_fit − M)/M. Parameters alpha1,
// alpha2 [H], beta1, beta2 [1/m], ordered so that beta1 < beta2. The start comes from peeling
// two exponentials off log M. Derived: max_relative_deviation.
FitReport FitExponentialMz(const CurveData& curve, const CurveFitOptions& options = {});

// Eq 50 fitted to x = z [m] (equilibrium height), y = V_rms [V] by least squares on V
// (the paper's §5.2). Parameters gamma [V/m], delta [V]. Derived: relative_l2_error_percent,
// the paper's sqrt(Σ(V − γz − δ)² / Σ V²) × 100.
FitReport FitSemiEmpirical(const CurveData& heights, const CurveFitOptions& options = {});

// Eq 5 of seed 003 fitted to x [m] (gap), y = L [H] with residuals (L_fit − L)/rms(L).
// Parameters L_inf [H], k1 [H m], k2 [m]. Derived at x_e: L_e [H], K_x [H/m], K_2x [H/m²].
FitReport FitInductanceGap(const CurveData& curve, double x_e, const CurveFitOptions& options = {});

}  // namespace maglev::identify
