// Gain design for the tuned-LC suspension: NLopt searches (K_p, T, n) to minimise the worst
// spectral abscissa of the true closed-loop modes over one or more parameter sets.
#pragma once

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tuned_lc/characteristic.h"
#include "tuned_lc/model.h"

namespace maglev {
class Progress;
}  // namespace maglev

namespace maglev::design {

struct GainDesignOptions {
  TunedLcDesignBounds bounds;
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

// One sign's outcome. Pessimistic defaults: infeasible until a design is found.
struct SignDesign {
  int sign = 0;
  bool feasible = false;  // worst abscissa < 0 and every damping constraint met
  TunedLcGains gains;
  double spectral_abscissa = HUGE_VAL;  // worst over the parameter sets [1/s]
  double min_slow_damping = 0.0;        // worst over the sets
  TunedLcModes modes;                   // at the nominal parameters
  long evaluations = 0;
};

struct GainDesignResult {
  std::vector<SignDesign> by_sign;
  size_t best = 0;  // index into by_sign of the best feasible (else best abscissa)
  bool feasible() const { return by_sign[best].feasible; }
  double seconds = 0.0;
  size_t parameter_sets = 1;
};

// `sets` holds the parameter sets to be robust against (the nominal first). `progress` (may
// be null) shows the search's steps.
GainDesignResult DesignGains(const std::vector<TunedLcParameters>& sets,
                             const GainDesignOptions& options, Progress* progress = nullptr);

// The objective the search minimises, exposed for tests and the benchmark: the worst spectral
// abscissa over `sets`, plus 1e3 [1/s] per unit of damping ratio below `min_damping`.
double DesignObjective(const std::vector<TunedLcParameters>& sets, const TunedLcGains& gains,
                       double min_damping);

nlohmann::json ToJson(const GainDesignResult& result);

}  // namespace maglev::design
