// Helpers for the command line a result records (its `command`): values as the user could
// retype them without losing digits.
#pragma once

#include <sstream>
#include <string>

namespace maglev {

// The shortest decimal form of `v` that reads back as `v` (120, 0.94, 1.0000001e-05).
inline std::string Exact(double v) {
  std::string text;
  for (int digits = 6; digits <= 17; ++digits) {
    std::ostringstream os;
    os.precision(digits);
    os << v;
    text = os.str();
    if (std::stod(text) == v) break;
  }
  return text;
}

}  // namespace maglev
