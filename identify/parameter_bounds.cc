#include "identify/parameter_bounds.h"

#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace maglev::identify {

ParameterBox FreeParameterBox(const std::string& name, double start, FitCoordinate coordinate,
                              const BoundsMap& bounds, const std::string& model_file) {
  const bool log = coordinate == FitCoordinate::kLog;
  if (log && !(start > 0.0))
    throw InputError(model_file + ": the starting value of " + name + " is " +
                     std::to_string(start) + "; a free parameter is fitted as log(" + name +
                     ") and must start > 0");
  const auto b = bounds.find(name);
  if (b == bounds.end()) {
    if (log) return {start / 100.0, start * 100.0};
    if (start == 0.0)
      throw InputError("--bounds: give the range of " + name +
                       " (it starts at 0, so it has no default range)");
    return {start - 100.0 * std::fabs(start), start + 100.0 * std::fabs(start)};
  }
  const ParameterBox box{b->second.first, b->second.second};
  if (log && (!(box.lower > 0.0) || !(box.upper > box.lower)))
    throw InputError("--bounds " + name + ": need 0 < lower < upper");
  if (!(box.upper > box.lower)) throw InputError("--bounds " + name + ": need lower < upper");
  if (start < box.lower || start > box.upper) {
    std::ostringstream os;
    os << model_file << ": the starting value " << name << " = " << start
       << " lies outside its bounds [" << box.lower << ", " << box.upper << "] (--bounds)";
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
