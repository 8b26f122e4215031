// Validators of numeric options: a value must be a finite number in a range (CLI11's Range
// lets NaN through and prints its bounds with %f: "0.000000" for 1e-14, 310 digits for DBL_MAX).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

namespace maglev::cli {

// A finite number in [lo, hi], or in (lo, hi] if `open_below`; the message names the range
// with %g-style bounds.
inline CLI::Validator FiniteIn(double lo, double hi, bool open_below) {
  std::ostringstream range;
  range << (open_below ? "(" : "[") << lo << ", " << hi << "]";
  const std::string text = range.str();
  return CLI::Validator(
      [lo, hi, open_below, text](std::string& value) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(value.c_str(), &end);
        if (value.empty() || end != value.c_str() + value.size()) return "'" + value + "' is not a number";
        if (!std::isfinite(x)) return "'" + value + "' is not a finite number";
        if (!((open_below ? x > lo : x >= lo) && x <= hi)) return "value " + value + " is outside " + text;
        return "";
      },
      "NUMBER in " + text);
}

inline CLI::Validator Within(double lo, double hi) { return FiniteIn(lo, hi, false); }
inline CLI::Validator PositiveUpTo(double hi) { return FiniteIn(0.0, hi, true); }

}  // namespace maglev::cli
