// The search box of free parameters fitted as θ = log p (ring and tuned-LC identification).
#pragma once

#include <map>
#include <set>
#include <string>
#include <utility>

namespace maglev::identify {

using BoundsMap = std::map<std::string, std::pair<double, double>>;  // name → (lower, upper)

struct ParameterBox {
  double lower = 0.0, upper = 0.0;
};

// --bounds for `name` if given, else [start/100, 100·start]. InputError, naming `model_file` and
// the parameter, if start <= 0 (log p needs p > 0), the bounds are not 0 < lower < upper, or the
// start lies outside them.
ParameterBox FreeParameterBox(const std::string& name, double start, const BoundsMap& bounds,
                              const std::string& model_file);

// InputError for a --bounds entry that names no free parameter.
void RequireBoundsOnFreeParameters(const BoundsMap& bounds, const std::set<std::string>& free);

}  // namespace maglev::identify
