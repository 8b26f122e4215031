#include "inductance/z_grid.h"

#include <cmath>
#include <cstdlib>

#include "common/errors.h"

namespace maglev {
namespace {

double ParseNumber(const std::string& text, const std::string& spec, const char* what) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end != begin + text.size() || !std::isfinite(v)) {
    throw InputError("--z '" + spec + "': " + what + " '" + text + "' is not a finite number (m)");
  }
  return v;
}

}  // namespace

std::vector<double> ParseZGrid(const std::string& spec) {
  const size_t c1 = spec.find(':');
  if (c1 == std::string::npos) return {ParseNumber(spec, spec, "value")};
  const size_t c2 = spec.find(':', c1 + 1);
  if (c2 == std::string::npos || spec.find(':', c2 + 1) != std::string::npos) {
    throw InputError("--z '" + spec + "': expected START:STOP:STEP or a single VALUE (m)");
  }
  const double start = ParseNumber(spec.substr(0, c1), spec, "START");
  const double stop = ParseNumber(spec.substr(c1 + 1, c2 - c1 - 1), spec, "STOP");
  const double step = ParseNumber(spec.substr(c2 + 1), spec, "STEP");
  if (step <= 0.0) throw InputError("--z '" + spec + "': STEP must be > 0");
  if (stop < start) throw InputError("--z '" + spec + "': STOP must be >= START");
  const double count = std::floor((stop - start) / step + 1e-9) + 1.0;
  if (count > 1e6) throw InputError("--z '" + spec + "': more than 1e6 points");
  std::vector<double> z;
  for (int i = 0; i < static_cast<int>(count); ++i) z.push_back(start + i * step);
  return z;
}

}  // namespace maglev
