// Profile likelihoods of a trace fit (after pyPESTO's `profile` and Data2Dynamics' PLE; method
// in docs/identification.md): for a free parameter j, the profile on its fit coordinate θ_j
//   PL(θ_j) = min over the other free θ of cost(θ),   Δ(θ_j) = 2 (PL(θ_j) − cost(θ̂)),
// traced both ways from the optimum θ̂ — each point re-optimised from its neighbour (warm
// start), the step adapted so that √Δ grows by about √threshold / points per step, a point
// solved again when the profile drops below its neighbour — until Δ exceeds the threshold,
// the parameter's bound or the step limit. The likelihood-ratio interval is where Δ crosses
// the threshold (χ²₁ quantile when σ is given; s² F(1, N − P) when any σ is estimated).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "identify/trace_least_squares.h"
#include "results/fit_report.h"

namespace maglev {
class Progress;
}  // namespace maglev

namespace maglev::identify {

struct ProfileOptions {
  // The free parameters to profile (names as in --free), in the order given; absent: none.
  std::optional<std::vector<std::string>> parameters;
  double level = 0.95;  // of the likelihood-ratio interval
  // Each step aims at √Δ growing by √threshold / points: about `points` points per side up to
  // the threshold for a quadratic profile (equally spaced in θ), one more beyond it.
  int points = 6;
  int max_steps = 30;  // points per side before it stops as "step_limit"
  // The step in θ grows at most by this factor per point (flat stretches reach the bound).
  double max_growth = 3.0;
  // A drop of Δ by more than this below the previous point (or below 0) counts as a jump down:
  // the previous points are solved again from the new one (a better optimum is warned of).
  // Above the cost's noise from the integration tolerance.
  double jump_tolerance = 0.05;
  std::string Validate() const;  // reason, or "" if usable
};

// The indices into `free_names` of `*options.parameters` (absent: none). InputError naming the
// parameter for an empty list, a name given twice, a name in `fixed_names` (not free) or an unknown name.
std::vector<size_t> ResolveProfiled(const ProfileOptions& options, const std::vector<std::string>& free_names,
                                    const std::vector<std::string>& fixed_names);

// The likelihood-ratio threshold on Δ(2 cost) at `level`: χ²₁ quantile (`sigma_estimated`
// false), else s² F(1, residuals − free) with s² = 2 cost / (residuals − free). Sets *rule.
double ProfileThreshold(double level, bool sigma_estimated, double cost, size_t residuals, size_t free,
                        std::string* rule);

// What the profiles start from: the fit's optimum and its report.
struct ProfileStart {
  const std::vector<FitBox>* boxes = nullptr;  // of the free parameters, in θ order
  std::vector<double> theta;                   // the optimum θ̂
  double cost = 0.0;                           // cost(θ̂)
  const FitReport* report = nullptr;           // names, units, std errors, at_bound of the free ones
  double threshold = 0.0;                      // ProfileThreshold
  std::string rule;
};

// Profiles the parameters `which` (indices into the free parameters), each side a task on a
// pool of `threads` workers; every task builds its own problem with `build` and holds θ_j
// with a ceres::SubsetManifold. Fills the returned profiles, appends warnings to *warnings
// (profile_better_optimum: a point below the optimum's cost; practically_non_identifiable)
// and notes to *notes. `progress` (may be null) shows the sides done.
LikelihoodProfiles ProfileLikelihoods(const ProblemBuilder& build, const ProfileStart& start,
                                      const std::vector<size_t>& which, const ProfileOptions& options,
                                      const LeastSquaresOptions& solver, int threads,
                                      std::vector<IdentifiabilityWarning>* warnings,
                                      std::vector<std::string>* notes, Progress* progress = nullptr);

}  // namespace maglev::identify
