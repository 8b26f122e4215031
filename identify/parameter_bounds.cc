#include "identify/parameter_bounds.h"

#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace maglev::identify {

ParameterBox FreeParameterBox(const ParameterSlot& slot, double start, const BoundsMap& bounds,
                              const std::string& model_file) {
  const std::string& name = slot.name;
  const bool log = slot.coordinate == FitCoordinate::kLog;
  if (log && !(start > 0.0))
    throw InputError(model_file + ": the starting value of " + name + " is " +
                     std::to_string(start) + "; a free parameter is fitted as log(" + name +
                     ") and must start > 0");
  const auto given = bounds.find(name);
  const std::optional<std::pair<double, double>> b =
      given != bounds.end() ? std::optional(given->second) : slot.bounds;
  if (!b) {
    if (log) return {start / 100.0, start * 100.0};
    if (start == 0.0)
      throw InputError("--bounds: give the range of " + name +
                       " (it starts at 0, so it has no default range)");
    return {start - 100.0 * std::fabs(start), start + 100.0 * std::fabs(start)};
  }
  const ParameterBox box{b->first, b->second};
  const std::string option = given != bounds.end() ? "--bounds" : "its default bounds";
  if (log && (!(box.lower > 0.0) || !(box.upper > box.lower)))
    throw InputError(option + " " + name + ": need 0 < lower < upper");
  if (!(box.upper > box.lower)) throw InputError(option + " " + name + ": need lower < upper");
  if (start < box.lower || start > box.upper) {
    std::ostringstream os;
    os << model_file << ": the starting value " << name << " = " << start
       << " lies outside its bounds [" << box.lower << ", " << box.upper << "] (" << option << ")";
    throw InputError(os.str());
  }
  return box;
}

void RequireBoundsOnFreeParameters(const BoundsMap& bounds, const std::set<std::string>& free) {
  for (const auto& [name, range] : bounds)
    if (!free.count(name))
      throw InputError("--bounds: '" + name + "' is not a free parameter (--free)");
}

}  // namespace maglev::identify
