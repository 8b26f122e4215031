// Validators of numeric options: a value must be a finite number in a closed range (CLI11's
// Range lets NaN through and prints its bounds with %f: "0.000000" for 1e-14, 310 digits for
// DBL_MAX).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

namespace maglev::cli {

// A finite number in [lo, hi]; the message names the range with %g-style bounds.
inline CLI::Validator Within(double lo, double hi) {
  std::ostringstream range;
  range << "[" << lo << ", " << hi << "]";
  const std::string text = range.str();
  return CLI::Validator(
      [lo, hi, text](std::string& value) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(value.c_str(), &end);
        if (value.empty() || end != value.c_str() + value.size()) return "'" + value + "' is not a number";
        if (!std::isfinite(x)) return "'" + value + "' is not a finite number";
        if (!(x >= lo && x <= hi)) return "value " + value + " is outside " + text;
        return "";
      },
      "NUMBER in " + text);
}

// A finite number > 0 (and at most `hi`).
inline CLI::Validator PositiveUpTo(double hi) {
  std::ostringstream range;
  range << "(0, " << hi << "]";
  const std::string text = range.str();
  return CLI::Validator(
      [hi, text](std::string& value) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(value.c_str(), &end);
        if (value.empty() || end != value.c_str() + value.size()) return "'" + value + "' is not a number";
        if (!std::isfinite(x)) return "'" + value + "' is not a finite number";
        if (!(x > 0.0 && x <= hi)) return "value " + value + " is outside " + text;
        return "";
      },
      "NUMBER in " + text);
}

}  // namespace maglev::cli
