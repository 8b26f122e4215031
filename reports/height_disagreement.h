// Two fitted ring models of a report predicting the same quantity — the equilibrium heights at
// the measured voltages, e.g. the ring identified from switch-on traces (eq 12 M(z)) and the
// semi-empirical fit of the heights (eq 52 M(z)): how far apart they are against their
// uncertainties (height_uncertainty.h), in one plain sentence with a verdict.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reports/height_uncertainty.h"
#include "reports/result_file.h"
#include "reports/rig_models.h"

namespace maglev::reports {

// Beyond this many combined standard errors two predictions disagree.
constexpr double kDisagreeSigmas = 3.0;

// The measured heights of the first semi-empirical fit among the results (its heights CSV);
// empty when there is none.
struct MeasuredHeights {
  std::vector<double> V_rms, z;   // V, m
  std::optional<double> scatter;  // m, the fit's rms residual in V over γ
  std::string source;             // the CSV as recorded
};
MeasuredHeights ReadMeasuredHeights(const std::vector<ResultFile>& results);

struct HeightComparison {
  std::string a, b;                     // the two models' labels (RingVariant::label)
  std::vector<double> V_rms;            // V, the measured voltages
  std::vector<HeightPrediction> za, zb;  // each model's height ± σ there
  std::vector<double> sigmas;           // |z_a − z_b| / √(σ_a² + σ_b²) per voltage, NaN without σ
  std::optional<size_t> worst;          // the voltage index of the largest finite sigmas
  double rms_a = NAN, rms_b = NAN;      // m, each model against the measured heights
  bool disagree = false;                // sigmas[*worst] > kDisagreeSigmas
  std::string verdict;                  // the plain-words sentence(s)
};

// Every pair of fitted ring models (RingVariant with fitted_by) at the measured voltages;
// none without measured heights.
std::vector<HeightComparison> CompareFittedHeights(const std::vector<ResultFile>& results, const RigSet& rigs,
                                                   const MeasuredHeights& measured);

}  // namespace maglev::reports
