#include "reports/goal_table.h"

#include <cmath>

#include "results/results_text.h"

namespace maglev::reports {

std::vector<std::string> GoalTableHeader() { return {"goal", "asked", "predicted (linear)", "measured (nonlinear)", "verdict"}; }

namespace {

std::string Asked(const GoalCheck& g) {
  if (g.sense == "max") return "≤ " + FormatGoalValue(g, g.bound);
  if (g.sense == "min") return "≥ " + FormatGoalValue(g, g.bound);
  if (g.sense == "match") return "measured within " + FormatGoalValue(g, g.bound) + " of predicted";
  return "— (reported)";
}

}  // namespace

std::vector<Row> GoalTableRows(const std::vector<GoalCheck>& rows) {
  std::vector<Row> out;
  for (const GoalCheck& g : rows)
    out.push_back({{g.name}, {Asked(g)}, {FormatGoalValue(g, g.predicted), "num"}, {FormatGoalValue(g, g.measured), "num"},
                   g.sense.empty() ? Cell{""} : g.passes ? Cell{"pass", "pass"} : Cell{"FAIL", "fail"}});
  return out;
}

std::string GoalVerdicts(const std::vector<GoalCheck>& rows) {
  std::string out;
  for (const GoalCheck& g : rows) {
    if (g.sense.empty()) continue;
    const double v = std::isnan(g.measured) ? g.predicted : g.measured;
    out += (out.empty() ? "" : "; ") + g.name + " " + FormatGoalValue(g, v) + " (" + Asked(g) + ") " +
           (g.passes ? "pass" : "FAIL");
  }
  return out;
}

std::vector<Row> MarginRows(const LoopMargins& m) {
  if (!m.problem.empty()) return {{{"margins"}, {m.problem}, {""}, {""}}};
  auto row = [](const std::string& name, double v, const std::string& unit, double at) {
    return Row{{name}, {std::isinf(v) ? "none" : FormatNumber(v, 4), "num"}, {unit}, {FormatNumber(at, 4), "num"}};
  };
  return {row("gain margin, gain rising", m.gain_margin_up_db, "dB", m.gain_margin_up_rad_s),
          row("gain margin, gain falling", m.gain_margin_down_db, "dB", m.gain_margin_down_rad_s),
          row("phase margin", m.phase_margin_deg, "°", m.crossover_rad_s),
          row("delay margin", m.delay_margin_s, "s", m.delay_crossover_rad_s),
          row("sensitivity peak Ms", m.Ms, "", m.Ms_rad_s),
          row("noise gain (peak)", m.noise_peak, m.noise_unit, m.noise_peak_rad_s),
          row("noise gain (rms)", m.noise_rms, m.noise_unit, NAN)};
}

}  // namespace maglev::reports
