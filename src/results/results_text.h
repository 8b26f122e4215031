// The terminal summaries of the command results (results/command_results.h): what
// `maglev equilibrium`, `roots` and `design` print on stdout without --json.
#pragma once

#include <string>

#include "results/ball_design_result.h"
#include "results/command_results.h"

namespace maglev {

// Heights (m), RMS currents (A) and mean forces (N) at one V_rms.
std::string Summary(const RingEquilibrium& eq);
// A_e, B_e (A), rho (ohm), F_e (N), and the relaxed gap x_0 (m) when `spring`.
std::string Summary(const TunedLcStaticResult& result, bool spring);
// The gains (or "uncontrolled"), the true and spurious roots [1/s], stability, dominant pair.
std::string Summary(const RootsResult& result);
// One line per sign searched, and the verification's predicted and measured decay rate.
std::string Summary(const DesignResult& result);
// The ball levitator's design: gains before and after, their poles and margins, the goals and
// the step checks, and --verify.
std::string Summary(const BallDesignResult& result);

// The margins on one line: gain margin up/down, phase, delay, Ms, noise gain.
std::string MarginsLine(const LoopMargins& margins);
// A table of goal rows: name, asked, predicted, measured, pass/FAIL (reported-only rows: no verdict).
std::string GoalTable(const std::vector<GoalCheck>& rows);
// A goal row's value as shown (overshoot in %, a margin with its unit; "-" for NaN, "none" for ±inf).
std::string FormatGoalValue(const GoalCheck& row, double value);

}  // namespace maglev
