// The search box of a free parameter of a trace fit, fitted as θ = log p or θ = p.
#pragma once

#include <map>
#include <set>
#include <string>
#include <utility>

#include "rig/rig.h"

namespace maglev::identify {

using BoundsMap = std::map<std::string, std::pair<double, double>>;  // name → (lower, upper)

struct ParameterBox {
  double lower = 0.0, upper = 0.0;
};

// --bounds for the slot if given, else the slot's own bounds, else [start/100, 100·start] for
// θ = log p and start ∓ 100 |start| for θ = p. InputError, naming `model_file` and the parameter, if a log
// parameter's start is <= 0 (log p needs p > 0) or its bounds are not 0 < lower < upper, if
// lower >= upper, if a linear parameter starts at 0 without --bounds, or if the start lies
// outside the bounds.
ParameterBox FreeParameterBox(const ParameterSlot& slot, double start, const BoundsMap& bounds,
                              const std::string& model_file);

// InputError for a --bounds entry that names no free parameter.
void RequireBoundsOnFreeParameters(const BoundsMap& bounds, const std::set<std::string>& free);

}  // namespace maglev::identify
