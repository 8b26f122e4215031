// The scalar quantities of a result that a regression comparison checks: every parameter,
// standard error, derived quantity, fit statistic and design metric, under a stable key.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reports/result_file.h"

namespace maglev::reports {

// Keys "<result label>:<name>", e.g. "identify:R1", "identify:R1.std_error",
// "design:sign+1.spectral_abscissa", "equilibrium:V_rms=120.z0_periodic"; a null value
// where the result holds null (e.g. the ring cannot lift).
using Quantity = BaselineQuantity;

// In a fixed order (the result's own). Wall times and evaluation counts are left out: they
// are not properties of the rig.
std::vector<Quantity> ExtractQuantities(const ResultFile& result);

}  // namespace maglev::reports
