// Regression tolerances: per quantity, absolute or relative. A quantity passes when
//   |current − baseline| <= max(absolute, relative · |baseline|).
// Rules are glob patterns over the quantity key (quantities.h); the first matching rule
// wins, the rules of a TOML override file (docs/reports.md) before the built-in defaults.
#pragma once

#include <string>
#include <vector>

namespace maglev::reports {

struct Tolerance {
  double absolute = 0.0;  // in the quantity's unit
  double relative = 0.0;  // of |baseline|
  bool Accepts(double baseline, double current) const;
  std::string Describe() const;  // "rel 1e-06", "abs 1e-06", "rel 1e-06 | abs 1e-12", "exact"
};

struct ToleranceRule {
  std::string pattern;  // '*' any run of characters, '?' any one
  Tolerance tolerance;
  std::string origin;   // "built-in" or "file:line"
};

class Tolerances {
 public:
  // The built-in rules (listed in docs/reports.md).
  static Tolerances Defaults();
  // Prepends the [[rule]] tables of `path` (match = "glob", relative = x, absolute = y).
  // InputError naming the file and line for a syntax error, an unknown key, a missing
  // `match`, or a negative or non-numeric tolerance.
  void LoadOverrides(const std::string& path);

  const ToleranceRule& For(const std::string& key) const;  // the catch-all "*" always matches
  const std::vector<ToleranceRule>& rules() const { return rules_; }

 private:
  Tolerances() = default;  // through Defaults(), so the catch-all is always last
  std::vector<ToleranceRule> rules_;
};

// Glob match of `text` against `pattern` (by fnmatch(3)): '*' any run (across '/' too), '?' one
// character; every other character, brackets and backslashes included, matches itself.
bool GlobMatch(const std::string& pattern, const std::string& text);

}  // namespace maglev::reports
