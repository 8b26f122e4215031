// The result of every fit (maglev::identify) (curve fits and trace identification): fitted
// parameters with standard errors, the correlation matrix, statistics per channel, the
// termination reason and identifiability warnings; written as the results JSON of docs/file_formats.md
// by results/results_json.h.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace maglev {

struct FitParameter {
  std::string name;  // the paper's symbol: "R1", "alpha1", "gamma", "L_inf", ...
  std::string unit;  // SI unit, e.g. "Ohm"
  double value = 0.0;
  double start = 0.0;                 // the value the fit started from
  std::optional<double> std_error;    // absent when fixed or not identifiable
  bool fixed = false;
  bool identifiable = true;           // false: the data do not determine it (no std_error)
  std::string at_bound;               // "lower" or "upper": ended on that bound (to 1e-6 relative); ""
};

// Whether one measured channel's residuals at the optimum look like the noise they are weighted
// by (identify/goodness_of_fit.h): the size of the residuals, their whiteness, and their
// independence from the input. Each test rejects at p < alpha.
struct ChannelGoodness {
  double alpha = 1e-3;
  double dof = 0.0;                       // samples less the channel's share of the free parameters
  std::optional<double> chi2_p_value;     // σ given: P(χ²_dof >= Σ r²)
  std::optional<double> noise_ratio;      // σ estimated: rms residual / σ̂
  std::optional<double> noise_ratio_limit;  // its 1 − alpha quantile under the model
  int lags = 0;                           // autocorrelation lags 1..lags tested
  double band = 0.0;                      // 99 % band of one lag's autocorrelation, ±2.576/√N
  double max_autocorrelation = 0.0;       // max |r_k| over the lags
  std::vector<double> autocorrelation;    // r_k, k = 1..lags (the report draws them)
  int lags_outside_band = 0;
  double whiteness_p = 1.0;               // Ljung–Box portmanteau test over the lags
  std::optional<double> input_max_correlation;  // max |r_εu(k)|, k = 0..lags
  std::optional<double> input_p;          // its test (decorrelated by the input's own correlation)
  bool misfit = false;
  std::string reason;                     // which tests rejected, in words
};

// Fit statistics of one measured channel (or one curve), in the channel's own unit.
struct ChannelStatistics {
  std::string source;   // trace or curve file
  std::string channel;  // "i1", "z", "M", ...
  std::string unit;
  size_t samples = 0;
  double sigma = 0.0;             // noise level used as weight (same unit)
  bool sigma_estimated = false;   // estimated from the data rather than given
  double rms_residual = 0.0;      // sqrt(mean((model − data)²))
  double chi2_per_sample = 0.0;   // mean(((model − data)/sigma)²)
  double relative_l2 = 0.0;       // sqrt(Σ(model − data)² / Σ data²)
  // NRMSE fit, % (MATLAB's `compare`): 100 (1 − ‖data − model‖ / ‖data − mean(data)‖); 100 is a
  // perfect prediction, 0 no better than the mean (trace fits and validations).
  std::optional<double> fit_percent;
  std::optional<ChannelGoodness> goodness;  // trace fits
};

struct IdentifiabilityWarning {
  // no_effect | rank_deficient | poor_direction | poorly_determined (identifiability; older
  // files: correlated); misfit (a
  // channel's residuals are not noise); at_bound (a parameter ended on a bound); local_minima,
  // starts_disagree (converged starts far apart, identify/trace_least_squares.h);
  // practically_non_identifiable, profile_better_optimum (identify/profile_likelihood.h);
  // integration_error (the optimum moves when integrated 100× more accurately, trace fits)
  std::string kind;
  std::vector<std::string> parameters;  // the parameters involved
  std::string message;                  // what the data cannot determine
  std::string remedy;                   // which measurement or fixed value would resolve it
};

// A quantity derived from the fitted parameters (e.g. L_e, K_x at x_e), with its standard
// error by the delta method when the parameters it depends on are identifiable.
struct DerivedQuantity {
  std::string name, unit;
  double value = 0.0;
  std::optional<double> std_error;
};

// Confidence intervals of a curve fit (identify/curve_fits.h): the noise model the residuals
// assume, ν = N − P, and two-sided intervals value ± q σ_p of the parameters and derived
// quantities; q = t_{ν,(1+level)/2} (Student) when σ is estimated from the residual variance,
// the normal quantile when σ is given. With σ given, χ² = Σ ((model − data)/σ_k)² against χ²(ν).
struct ConfidenceInterval {
  std::string name;  // a parameter or derived quantity, in its unit
  double lower = 0.0, upper = 0.0;
};
struct FitIntervals {
  std::string noise_model;           // "relative": σ_k = σ |y_k|; "absolute": σ_k = σ
  std::optional<double> sigma;       // given σ (a fraction, or the unit of y); empty: estimated
  double dof = 0.0;                  // ν = N − P
  double level = 0.95;
  std::string distribution;          // "student_t" (σ estimated) | "normal" (σ given)
  double quantile = 0.0;             // q
  std::optional<double> chi2;        // σ given: Σ r²
  std::optional<double> chi2_per_dof;
  std::optional<double> chi2_p_value;  // P(χ²_ν >= χ²)
  std::vector<ConfidenceInterval> intervals;  // those with a standard error
};

// The directions of the fit coordinates φ (φ_j = log p_j; a linear parameter divided by its
// scale) along which the data determine the free parameters: the eigenvectors of the scaled
// Fisher information J_φᵀ J_φ (identify/uncertainty.h). Along a unit direction v the standard
// error of v·φ is s/√λ, relative for the log coordinates; a direction is poorly determined when
// that exceeds `threshold` (a property of the design, stable across noise realisations).
struct FitDirection {
  std::vector<double> components;  // unit vector over FitDirections::parameters
  // The combination the direction names, Π p_j^e_j over its dominant parameters (e_j: v_j over
  // the largest |v|, rounded to 1/4; the first one positive), e.g. "R2·l2⁻¹".
  std::string combination;
  std::vector<double> exponents;   // e_j, 0 for the parameters left out
  std::optional<double> std_error;              // s/√λ along v; absent for a null direction
  std::optional<double> combination_std_error;  // of Σ e_j φ_j: the named product's relative σ
  bool poorly_determined = false;  // std_error absent or above the threshold
};

struct FitDirections {
  std::vector<std::string> parameters;  // the free parameters, in fit order
  std::vector<double> scale;            // a linear coordinate's divisor; 0 for a log coordinate
  double threshold = 0.1;               // relative standard error above which v is poorly determined
  std::vector<FitDirection> directions; // weakest (largest std_error) first
};

// One start of a multi-start fit.
struct StartOutcome {
  std::vector<double> start, final;  // physical values of the free parameters
  double initial_cost = 0.0, final_cost = 0.0;
  bool converged = false;
  std::string termination = "FAILURE";
  std::string message = "not run";
  int iterations = 0;
};

// The profile likelihood of one free parameter (identify/profile_likelihood.h): the cost
// minimised over the other free parameters with this one held at each value, on its fit
// coordinate, both ways from the optimum until Δ(2 cost) exceeds the threshold.
struct ProfilePoint {
  double value = 0.0;  // the parameter (physical value)
  double delta = 0.0;  // 2 (profile cost − optimum cost)
};

// How one side of a profile ended.
//   threshold: crossed it (the interval's end is interpolated in √Δ between the two points);
//   bound: reached the parameter's bound below it (no end: one-sided or unbounded interval);
//   step_limit: the step limit below it (no end);
//   optimum_on_bound: the optimum lies on this bound (the parameter is at_bound);
//   solver_failure: a re-optimisation failed even with the smallest step (no end).
struct ProfileSide {
  std::optional<double> end;  // the interval's end on this side, if the profile crossed
  std::string termination = "solver_failure";
  double max_delta = 0.0;     // the largest Δ(2 cost) reached on this side
  std::string message;        // why it stopped, in words
};

struct ParameterProfile {
  std::string name, unit;
  bool log_coordinate = true;           // profiled on log p (else on p)
  double value = 0.0;                   // the optimum
  std::optional<double> std_error;      // σ̂ of the fit (the Gaussian interval), if reported
  std::optional<double> gaussian_lower, gaussian_upper;  // θ̂ ∓ 1.96 σ̂_θ on the fit coordinate
  std::vector<ProfilePoint> points;     // by value, the optimum (delta 0) included
  ProfileSide lower, upper;
  // identifiable (both sides crossed); practically_non_identifiable (a side stays below the
  // threshold up to the bound or the step limit); one_sided (optimum on a bound, the other
  // side crossed); incomplete (a side failed).
  std::string verdict = "incomplete";
  int solves = 0;                       // re-optimisations run
  int resolved = 0;                     // points solved again after the profile jumped down
};

// Every profile of one fit, with the likelihood-ratio threshold they share.
struct LikelihoodProfiles {
  double level = 0.95;
  double threshold = 0.0;  // Δ(2 cost) of the level's interval
  std::string rule;        // "chi2(1)" (σ given) or "s2 F(1, N-P)" (σ estimated)
  double seconds = 0.0;    // wall time of all profiles
  std::vector<ParameterProfile> parameters;
};

// Pessimistic defaults in the manner of ceres::Solver::Summary: a report that was never
// filled in says so.
struct FitReport {
  std::string command;                   // the command line that produced it
  std::vector<std::string> inputs;       // input files, hashed into the JSON (results_json.h)
  bool converged = false;
  std::string termination = "FAILURE";   // CONVERGENCE | NO_CONVERGENCE | FAILURE
  std::string message = "the fit was not run";
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;  // ½ Σ (weighted residual)²
  size_t residuals = 0;                         // number of residuals
  double residual_variance = 0.0;               // 2 cost / (residuals − free parameters)
  double seconds = 0.0;                         // wall time of the fit
  // Trace fits: how far the optimum of the cost integrated at rtol / 100 lies from the fitted
  // one, in standard errors (identify/trace_identification.cc, IntegrationShift); absent: not computed.
  std::optional<double> integration_shift;
  std::vector<FitParameter> parameters;         // free ones first, in fit order
  std::vector<std::string> correlation_names;   // the free parameters
  Eigen::MatrixXd correlation;                  // NaN where not identifiable
  std::vector<ChannelStatistics> channels;
  std::vector<DerivedQuantity> derived;
  std::vector<IdentifiabilityWarning> identifiability;
  std::optional<FitDirections> directions;  // fits with uncertainty (identify/uncertainty.h)
  std::vector<std::string> notes;  // e.g. estimated noise levels, ignored columns
  std::vector<StartOutcome> starts;  // trace fits: every start of the multi-start search
  // Trace fits: (measured trace, file of its fitted trace), recorded when written.
  std::vector<std::pair<std::string, std::string>> fitted_traces;
  std::optional<FitIntervals> intervals;  // curve fits: noise model, ν and the intervals
  LikelihoodProfiles profiles;  // trace fits with --profile; empty parameters: not computed

  const FitParameter& Parameter(const std::string& name) const;  // std::out_of_range if absent
  const DerivedQuantity& Derived(const std::string& name) const;  // std::out_of_range if absent
  // "" if every result a success reports is finite (cost, parameter values, derived
  // quantities, channel residuals), else the name of the first that is not, e.g.
  // "derived quantity relative_l2_error_percent (nan)".
  std::string NonFinite() const;
  // A multi-line human-readable summary (parameters ± std errors, statistics, warnings).
  std::string Summary() const;
};

}  // namespace maglev
