#include "reports/tolerances.h"

#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <toml++/toml.h>

#include "common/errors.h"

namespace maglev::reports {

bool Tolerance::Accepts(double baseline, double current) const {
  return std::fabs(current - baseline) <= std::max(absolute, relative * std::fabs(baseline));
}

std::string Tolerance::Describe() const {
  std::ostringstream os;
  os.precision(3);
  if (relative > 0.0) os << "rel " << relative;
  if (relative > 0.0 && absolute > 0.0) os << " | ";
  if (absolute > 0.0) os << "abs " << absolute;
  if (relative <= 0.0 && absolute <= 0.0) os << "exact";
  return os.str();
}

bool GlobMatch(const std::string& pattern, const std::string& text) {
  // Only '*' and '?' are wildcards: quantity keys hold brackets (channel[a.csv:z]), which a
  // pattern names literally, so '[', ']' and '\\' are escaped for fnmatch(3). No path
  // semantics: '*' also matches '/' and a leading '.'.
  std::string escaped;
  for (char c : pattern) {
    if (c == '[' || c == ']' || c == '\\') escaped += '\\';
    escaped += c;
  }
  return fnmatch(escaped.c_str(), text.c_str(), 0) == 0;
}

Tolerances Tolerances::Defaults() {
  // Every run is deterministic (seeded searches, fixed solver tolerances), so the defaults
  // only absorb what a different compiler or library build may move: about the solver
  // tolerances for values, looser for second-order quantities (standard errors, residual
  // statistics, the Prony fit of a simulated trace), exact for flags and integers.
  const std::vector<std::pair<const char*, Tolerance>> rules = {
      {"*.std_error", {0.0, 1e-2}},
      {"*:profile.*.identifiable", {0.0, 0.0}},
      {"*:profile.*", {0.0, 2e-2}},  // interval ends: second order, on a cost with integration noise
      {"*channel[*", {0.0, 1e-3}},
      {"*:final_cost", {0.0, 1e-3}},
      {"*:residual_variance", {0.0, 1e-3}},
      // The ball design (quantities of kind ball_design). As for the tuned-LC design the search
      // is deterministic for a seed, but another compiler or a sanitized build may move the
      // NLopt path slightly, so the gains fall to the catch-all (rel 1e-5) as the tuned-LC gains
      // do, and the pole figures get what gains within that tolerance can move: the design sits
      // at a min-max optimum where several poles nearly coincide (|z| ≈ 0.904 on the Quanser
      // rig), and all three gains scaled by 1 ± 1e-5 moved the worst |z| by +9.4e-5 and the
      // worst ζ by ±2.5e-4 (measured 2026-12-20 with boxes of width 2e-13 around the gains);
      // twice that is allowed. The predicted decay is the same |z| at the step's level.
      {"*:worst_spectral_radius", {2e-4, 0.0}},
      {"*:worst_damping", {5e-4, 0.0}},
      {"*verify.predicted_decay_per_sample", {2e-4, 0.0}},
      // The overshoot comes from the ADC/DAC-quantised nonlinear run: gains moved by 1e-5 left it
      // unchanged (same measurement), but a DAC step can flip, so 1e-3 of the step size.
      {"*:worst_step_overshoot", {1e-3, 1e-3}},
      {"*verify.overshoot", {1e-3, 1e-3}},
      // The margins of gains within the catch-all's 1e-5 move by about as much (smooth in the
      // gains away from a kink); the prefilter is bisected to 1e-4 of its 0.2 s box.
      {"*:worst_margins.*", {0.0, 1e-4}},
      {"*:gains.Tr", {4e-5, 0.0}},
      // Fitted to a simulated trace (an envelope fit, like the tuned-LC Prony fit): rel 1e-3 as
      // the rule below; this explicit entry keeps the reason beside the ball's key.
      {"*verify.measured_decay_per_sample", {0.0, 1e-3}},
      {"*verify.passes", {0.0, 0.0}},
      {"*verify.measured_*", {0.0, 1e-3}},
      {"*spectral_abscissa", {1e-6, 1e-6}},
      {"*decay_rate", {1e-6, 1e-6}},
      {"*dominant_pair.re", {1e-6, 1e-6}},
      {"*feasible", {0.0, 0.0}},
      {"*stable", {0.0, 0.0}},
      {"*converged", {0.0, 0.0}},
      {"*decays", {0.0, 0.0}},
      {"*.n", {0.0, 0.0}},
      {"*", {1e-12, 1e-5}},
  };
  Tolerances t;
  for (const auto& [pattern, tolerance] : rules) t.rules_.push_back({pattern, tolerance, "built-in"});
  return t;
}

void Tolerances::LoadOverrides(const std::string& path) {
  toml::table doc;
  try {
    doc = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
       << e.description();
    throw InputError(os.str());
  }
  auto where = [&](const toml::node& n) {
    return path + ":" + std::to_string(n.source().begin.line) + ": ";
  };
  std::vector<ToleranceRule> loaded;
  for (const auto& [key, node] : doc) {
    if (key.str() != "rule" || !node.is_array_of_tables())
      throw InputError(where(node) + "unknown key '" + std::string(key.str()) +
                       "' (expected [[rule]] tables with match, relative, absolute)");
  }
  if (const toml::array* rules = doc["rule"].as_array()) {
    for (const toml::node& n : *rules) {
      const toml::table& t = *n.as_table();
      ToleranceRule rule;
      rule.origin = where(t);
      rule.origin.resize(rule.origin.size() - 2);  // "file:line"
      for (const auto& [k, v] : t) {
        const std::string name(k.str());
        if (name == "match") {
          if (!v.is_string()) throw InputError(where(v) + "key 'rule.match' must be a string");
          rule.pattern = *v.value<std::string>();
        } else if (name == "relative" || name == "absolute") {
          const std::optional<double> x = v.value<double>();
          if (!x || !(*x >= 0.0) || !std::isfinite(*x))
            throw InputError(where(v) + "key 'rule." + name + "' must be a number >= 0");
          (name == "relative" ? rule.tolerance.relative : rule.tolerance.absolute) = *x;
        } else {
          throw InputError(where(v) + "unknown key 'rule." + name +
                           "' (expected match, relative, absolute)");
        }
      }
      if (rule.pattern.empty()) throw InputError(where(t) + "a [[rule]] needs a non-empty 'match'");
      loaded.push_back(std::move(rule));
    }
  }
  rules_.insert(rules_.begin(), loaded.begin(), loaded.end());
}

const ToleranceRule& Tolerances::For(const std::string& key) const {
  for (const ToleranceRule& r : rules_)
    if (GlobMatch(r.pattern, key)) return r;
  return rules_.back();  // the built-in catch-all "*"
}

}  // namespace maglev::reports
