// Curve fits with Ceres (all in curve_fits.cc):
//   exponential     M(z) = α1 e^(−β1 z) + α2 e^(−β2 z)            (seed 000, eq 12)
//   semi_empirical  V_rms = γ z + δ from equilibrium heights       (seed 000, eq 50, §5.2)
//   inductance_gap  L(x) = L_inf + k1 / (x + k2)                    (seed 003, eq 5)
// Each derives its own starting point from the data, keeps positive parameters positive by
// a log parametrisation, and returns a FitReport with standard errors and 95 % intervals
// (docs/identification.md, "Noise models and intervals"):
//   residual r_k = (f(x_k) − y_k)/w_k with w_k = |y_k| (relative noise, σ_k = σ |y_k|) or
//   w_k = rms(y) (absolute noise, σ_k = σ), times σ when σ is given;
//   covariance C = s² (JᵀJ)⁻¹ with s² = Σ r²/ν, ν = N − P, when σ is estimated, and (JᵀJ)⁻¹
//   with the weights σ_k when σ is given; interval p ± q σ_p with q = t_{ν,(1+level)/2}
//   (σ estimated) or the normal quantile (σ given, which also tests χ² = Σ r² against χ²(ν)).
// A fit that does not converge throws SolverError with Ceres's reason; unusable data throw
// InputError naming the source.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "results/fit_report.h"

namespace maglev::identify {

// Which noise the residuals assume: relative, σ_k = σ |y_k|; absolute, σ_k = σ.
enum class NoiseModel { kRelative, kAbsolute };
const char* NoiseModelName(NoiseModel m);  // "relative" | "absolute"

struct CurveFitOptions {
  // Residual weighting; empty: the fit's own (exponential relative, the others absolute).
  std::optional<NoiseModel> noise_model;
  // The noise level, a fraction (relative) or in the unit of y (absolute); empty: estimated
  // from the residual variance s².
  std::optional<double> sigma;
  double level = 0.95;  // two-sided confidence level of the reported intervals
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

// Eq 12 fitted to z [m], M [H], by default with relative residuals (M_fit − M)/M. Parameters
// alpha1, alpha2 [H], beta1, beta2 [1/m], ordered so that beta1 < beta2. The start comes from
// peeling two exponentials off log M. Derived: max_relative_deviation.
FitReport FitExponentialMz(const CurveData& curve, const CurveFitOptions& options = {});

// Eq 50 fitted to x = z [m] (equilibrium height), y = V_rms [V] by least squares on V (the
// paper's §5.2; by default absolute noise). Parameters gamma [V/m], delta [V]. Derived:
// relative_l2_error_percent, the paper's sqrt(Σ(V − γz − δ)² / Σ V²) × 100.
FitReport FitSemiEmpirical(const CurveData& heights, const CurveFitOptions& options = {});

// Eq 5 of seed 003 fitted to x [m] (gap), y = L [H], by default with absolute residuals
// (L_fit − L)/rms(L).
// Parameters L_inf [H], k1 [H m], k2 [m]. Derived at x_e: L_e [H], K_x [H/m], K_2x [H/m²].
FitReport FitInductanceGap(const CurveData& curve, double x_e, const CurveFitOptions& options = {});

}  // namespace maglev::identify
