// The least-squares machinery of the trace-identification engine: the search options, the
// robust residual, and the seeded parallel multi-start of Ceres' Levenberg–Marquardt over the
// fit coordinates θ (log p or p) within bounds (formulation in docs/identification.md).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ceres {
class LossFunction;
class Problem;
}  // namespace ceres

#include "results/fit_report.h"
#include "rig/rig.h"

namespace maglev {
class Progress;
}  // namespace maglev

namespace maglev::identify {

// How a trace fit searches. TraceIdentifyOptions (trace_identification.h) extends it.
struct LeastSquaresOptions {
  std::string loss = "none";  // none | huber | cauchy, on the weighted residuals
  double loss_scale = 3.0;    // where the robust loss departs from quadratic, in units of σ
  int starts = 1;             // start 0 is the model file; the others perturb it
  uint64_t seed = 1;
  double start_spread = 0.3;  // sd of the log-normal perturbation of the extra starts
  int threads = 2;            // worker threads (traces, or starts when there are fewer traces)
  int max_iterations = 50;    // Levenberg–Marquardt iterations per start
  // Ceres: |Δcost| < function_tolerance · cost, or |Δθ| < parameter_tolerance (|θ| + tol),
  // or max|projected gradient| < gradient_tolerance.
  double function_tolerance = 1e-6;
  double parameter_tolerance = 1e-8;
  double gradient_tolerance = 1e-10;
  // Ceres' projected line search along each step of the bounded problem. It asks for the
  // Jacobian at every trial point (its Armijo search interpolates cubically with the gradient);
  // off for the ring's profile solves, whose trial points cost the forward run alone
  // (IdentifyTraces). On the ball levitator, whose quantised cost is not smooth, its shorter
  // steps matter: without it the fit stops 40 higher in cost.
  bool line_search = true;
  std::string Validate() const;  // reason, or "" if usable
};

// ρ(r²) of the robust loss, applied to each weighted residual r by the square-root trick:
// ψ(r) = sign(r) √ρ(r²), dψ/dr = ρ'(r²) |r| / √ρ(r²), so that ½ Σ ψ² = ½ Σ ρ(r²).
class RobustResidual {
 public:
  RobustResidual(const std::string& loss, double scale);  // loss: none | huber | cauchy
  ~RobustResidual();
  // Returns ψ(r) and sets *slope = dψ/dr.
  double Apply(double r, double* slope) const;

 private:
  std::unique_ptr<ceres::LossFunction> loss_;
};

// A free parameter's start and bounds, physical values, and its fit coordinate θ(p).
struct FitBox {
  double start = 0.0, lower = 0.0, upper = 0.0;
  FitCoordinate coordinate = FitCoordinate::kLog;  // kLog: p > 0
  double ToTheta(double p) const { return coordinate == FitCoordinate::kLog ? std::log(p) : p; }
  double FromTheta(double theta) const {
    return coordinate == FitCoordinate::kLog ? std::exp(theta) : theta;
  }
};

// Builds the problem over the parameter block θ, bounds included; called once per start.
using ProblemBuilder = std::function<std::unique_ptr<ceres::Problem>(double* theta)>;

struct MultiStartResult {
  std::vector<StartOutcome> starts;
  size_t best = 0;                          // the best converged start
  std::vector<double> theta;                // its final θ
  // Its problem over `theta`: with one start the solved one (its costs cached at the
  // optimum), with several built afresh.
  std::unique_ptr<ceres::Problem> problem;
  MultiStartResult();
  MultiStartResult(MultiStartResult&&) noexcept;
  MultiStartResult& operator=(MultiStartResult&&) noexcept;
  ~MultiStartResult();
};

// Start 0 at the boxes' start values, starts 1… at seeded normal perturbations of θ (sd
// start_spread; for a linear coordinate, start_spread × max(|start|, (upper − lower)/100)),
// clamped to the bounds: one after another, each giving Ceres `threads_per_start` threads, if
// there is one start or threads_per_start ≥ threads (the memory of one running start, not of
// `threads`); else `threads` at a time, one thread each. First checks that the problem
// evaluates at start 0, else SolverError(start_failure). Fills report->converged,
// termination, message, iterations, initial_cost (start 0), final_cost, and notes on the
// starts. SolverError listing every start when none converges. `progress` (may be null) shows the starts done and the latest
// iteration's cost.
MultiStartResult SolveFromStarts(const ProblemBuilder& build, const std::vector<FitBox>& boxes,
                                 const LeastSquaresOptions& options, int threads_per_start,
                                 const std::string& start_failure, FitReport* report,
                                 Progress* progress = nullptr);

// Visits the residual blocks of `problem`, each a cost of the one parameter block θ (P values)
// without a loss function, with its residuals at θ and, if `with_jacobian`, its Jacobian there
// (N_k × P, row-major), from the cost functions themselves: a TraceCost serves the points its
// cache holds without integrating. False if a block has another form or cannot be evaluated.
using BlockVisitor = std::function<void(size_t block, const std::vector<double>& residuals, const double* jacobian)>;
bool VisitResidualBlocks(const ceres::Problem& problem, const double* theta, int P, bool with_jacobian,
                         const BlockVisitor& visit);

// After the uncertainty of the best start `best` is known (report->parameters[j].std_error for
// the free parameters, in start order): warns when another converged start ended more than 2 σ̂
// from it in some parameter — `local_minima` if its cost is higher by more than 1 (½Δχ² > 1: a
// distinct minimum), `starts_disagree` if not (a flat valley: the Gaussian σ̂ understate it).
void WarnOnDisagreeingStarts(size_t best, FitReport* report);

}  // namespace maglev::identify
