#include "identify/parameter_bounds.h"

#include <sstream>

#include "common/errors.h"

namespace maglev::identify {

ParameterBox FreeParameterBox(const std::string& name, double start, const BoundsMap& bounds,
                              const std::string& model_file) {
  if (!(start > 0.0))
    throw InputError(model_file + ": the starting value of " + name + " is " +
                     std::to_string(start) + "; a free parameter is fitted as log(" + name +
                     ") and must start > 0");
  ParameterBox box{start / 100.0, start * 100.0};
  if (const auto b = bounds.find(name); b != bounds.end()) {
    box = {b->second.first, b->second.second};
    if (!(box.lower > 0.0) || !(box.upper > box.lower))
      throw InputError("--bounds " + name + ": need 0 < lower < upper");
    if (start < box.lower || start > box.upper) {
      std::ostringstream os;
      os << model_file << ": the starting value " << name << " = " << start
         << " lies outside its bounds [" << box.lower << ", " << box.upper << "] (--bounds)";
      throw InputError(os.str());
    }
  }
  return box;
}

void RequireBoundsOnFreeParameters(const BoundsMap& bounds, const std::set<std::string>& free) {
  for (const auto& [name, range] : bounds)
    if (!free.count(name))
      throw InputError("--bounds: '" + name + "' is not a free parameter (--free)");
}

}  // namespace maglev::identify
