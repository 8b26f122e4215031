// The goal rows of a design (results/loop_margins.h GoalCheck) as report tables and a verdict
// line, shared by the summary, parameters and verification sections for both rigs.
#pragma once

#include <string>
#include <vector>

#include "reports/html.h"
#include "results/loop_margins.h"

namespace maglev::reports {

// Header and rows: goal, asked, predicted, measured, verdict (reported-only rows: none).
std::vector<std::string> GoalTableHeader();
std::vector<Row> GoalTableRows(const std::vector<GoalCheck>& rows);
// "overshoot 24.1 % (<= 25 %) pass; Ms 1.95 (<= 2) pass; ..." over the rows with a goal.
std::string GoalVerdicts(const std::vector<GoalCheck>& rows);
// The margins as table rows (quantity, value, unit, at [rad/s]).
std::vector<Row> MarginRows(const LoopMargins& m);

}  // namespace maglev::reports
