// Gain design for the tuned-LC suspension: NLopt searches (K_p, T, n) to minimise the worst
// spectral abscissa of the true closed-loop modes over one or more parameter sets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "results/command_results.h"
#include "results/loop_margins.h"
#include "tuned_lc/characteristic.h"
#include "tuned_lc/model.h"

namespace maglev {
class Progress;
}  // namespace maglev

namespace maglev::design {

struct GainDesignOptions {
  TunedLcDesignBounds bounds;
  LoopGoals goals;                // margins of the loop broken at E (design/lc_loop.h); none by default
  std::vector<int> signs = {-1};  // sign conventions to search, each reported
  uint64_t seed = 1;              // NLopt's generator (nlopt::srand) and the restart points
  // Global phase: DIRECT-L over (K_p, log10 T) for every integer n; evaluations per n.
  int global_evaluations = 150;
  // Local phase: Subplex from the best global point and from `restarts` seeded random points
  // of the best n and its neighbours; stops when |dx| < local_xtol (in the scaled box [0,1]^2).
  int local_evaluations = 400;
  int restarts = 1;
  double local_xtol = 1e-9;
  std::string Validate() const;  // empty if usable
};

// The result structs live with the other command results (results/command_results.h).
using maglev::GainDesignResult;
using maglev::SignDesign;

// `sets` holds the parameter sets to be robust against (the nominal first). `progress` (may
// be null) shows the search's steps.
GainDesignResult DesignGains(const std::vector<TunedLcParameters>& sets,
                             const GainDesignOptions& options, Progress* progress = nullptr);

// The objective the search minimises, exposed for tests and the benchmark: the worst spectral
// abscissa over `sets`, plus 1e3 [1/s] per unit of damping ratio below `min_damping`; with
// margin goals, a stable point that misses them scores 1e3 (1 + V/(1 + V)) (V the summed relative
// violation, MarginViolation) and an unstable one 1e4 + its abscissa, so every feasible point
// ranks above every infeasible one and every stable above every unstable.
double DesignObjective(const std::vector<TunedLcParameters>& sets, const TunedLcGains& gains,
                       double min_damping, const LoopGoals& goals = {});

// After the search (and --verify): the model file's gains and their roots, the chosen sign's
// goal rows (the spectral abscissa, the minimum damping, the margins; the verification's measured
// decay rate) and the failure message of a design that fails (the CLI's and the Python module's).
void JudgeTunedLcDesign(const TunedLcModel& model, const GainDesignOptions& options, DesignResult* result);

}  // namespace maglev::design
