// Regression mode: a baseline is the quantities (quantities.h) of a set of results stored
// as JSON; comparing current results against it gives one verdict per quantity.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reports/quantities.h"
#include "reports/result_file.h"
#include "reports/tolerances.h"

namespace maglev::reports {

// The baseline file (results/results_json.h: format maglev-baseline-1).
using maglev::Baseline;

// The quantities of `results`, written atomically as a baseline.
void WriteBaseline(const std::string& path, const std::vector<ResultFile>& results);
// InputError naming the file if it is missing, not JSON, or not a baseline (ReadBaseline).
Baseline LoadBaseline(const std::string& path);

enum class VerdictStatus { kPass, kFail, kMissing, kNew };

struct Verdict {
  std::string key, unit;
  std::optional<double> baseline, current;
  std::optional<double> difference;  // current − baseline, when both are numbers
  std::string tolerance;             // Tolerance::Describe() of the rule used
  VerdictStatus status = VerdictStatus::kFail;
  bool failed() const { return status == VerdictStatus::kFail || status == VerdictStatus::kMissing; }
};

// One verdict per baseline quantity (in baseline order), then one kNew per current quantity
// the baseline does not have. A null on both sides passes; a null on one side fails;
// a quantity of the baseline absent from the results is kMissing (a failure).
std::vector<Verdict> Compare(const Baseline& baseline, const std::vector<Quantity>& current,
                             const Tolerances& tolerances);

const char* StatusName(VerdictStatus status);  // PASS, FAIL, MISSING, NEW
// The verdict table as aligned plain text, and a one-line summary.
std::string FormatVerdictTable(const std::vector<Verdict>& verdicts);
std::string VerdictSummary(const std::vector<Verdict>& verdicts);

}  // namespace maglev::reports
