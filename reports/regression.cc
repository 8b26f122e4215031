#include "reports/regression.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "io/atomic_file.h"

namespace maglev::reports {
namespace {

std::string Format(const std::optional<double>& v) {
  if (!v) return "null";
  std::ostringstream os;
  os << std::setprecision(10) << *v;
  return os.str();
}

}  // namespace

void WriteBaseline(const std::string& path, const std::vector<ResultFile>& results) {
  Baseline b;
  for (const ResultFile& r : results) {
    b.results.push_back({std::filesystem::path(r.path).filename().string(), KindName(r.kind), r.command, r.hash});
    for (Quantity& q : ExtractQuantities(r)) b.quantities.push_back(std::move(q));
  }
  WriteFileAtomically(path, ToJsonText(b));
}

Baseline LoadBaseline(const std::string& path) { return ReadBaseline(path); }

std::vector<Verdict> Compare(const Baseline& baseline, const std::vector<Quantity>& current,
                             const Tolerances& tolerances) {
  std::map<std::string, const Quantity*> now;
  for (const Quantity& q : current) now[q.key] = &q;
  std::map<std::string, bool> in_baseline;
  std::vector<Verdict> out;
  for (const Quantity& b : baseline.quantities) {
    in_baseline[b.key] = true;
    Verdict v;
    v.key = b.key;
    v.unit = b.unit;
    v.baseline = b.value;
    const ToleranceRule& rule = tolerances.For(b.key);
    v.tolerance = rule.tolerance.Describe();
    const auto it = now.find(b.key);
    if (it == now.end()) {
      v.status = VerdictStatus::kMissing;
    } else {
      v.current = it->second->value;
      if (v.baseline && v.current) {
        v.difference = *v.current - *v.baseline;
        v.status = rule.tolerance.Accepts(*v.baseline, *v.current) ? VerdictStatus::kPass
                                                                   : VerdictStatus::kFail;
      } else {
        v.status = (!v.baseline && !v.current) ? VerdictStatus::kPass : VerdictStatus::kFail;
      }
    }
    out.push_back(std::move(v));
  }
  for (const Quantity& q : current) {
    if (in_baseline.count(q.key)) continue;
    Verdict v;
    v.key = q.key;
    v.unit = q.unit;
    v.current = q.value;
    v.status = VerdictStatus::kNew;
    out.push_back(std::move(v));
  }
  return out;
}

const char* StatusName(VerdictStatus s) {
  switch (s) {
    case VerdictStatus::kPass: return "PASS";
    case VerdictStatus::kFail: return "FAIL";
    case VerdictStatus::kMissing: return "MISSING";
    case VerdictStatus::kNew: return "NEW";
  }
  return "?";
}

std::string FormatVerdictTable(const std::vector<Verdict>& verdicts) {
  const std::vector<std::string> head = {"quantity", "unit", "baseline", "current", "difference",
                                         "tolerance", "verdict"};
  std::vector<std::vector<std::string>> rows;
  for (const Verdict& v : verdicts) {
    std::ostringstream diff;
    if (v.difference) diff << std::setprecision(3) << *v.difference;
    rows.push_back({v.key, v.unit, v.baseline || v.status != VerdictStatus::kNew ? Format(v.baseline) : "-",
                    v.status == VerdictStatus::kMissing ? "-" : Format(v.current), diff.str(),
                    v.tolerance, StatusName(v.status)});
  }
  std::vector<size_t> width(head.size());
  for (size_t c = 0; c < head.size(); ++c) {
    width[c] = head[c].size();
    for (const auto& r : rows) width[c] = std::max(width[c], r[c].size());
  }
  std::ostringstream os;
  auto line = [&](const std::vector<std::string>& cells) {
    for (size_t c = 0; c < cells.size(); ++c)
      os << std::left << std::setw(static_cast<int>(width[c])) << cells[c]
         << (c + 1 < cells.size() ? "  " : "\n");
  };
  line(head);
  for (const auto& r : rows) line(r);
  return os.str();
}

std::string VerdictSummary(const std::vector<Verdict>& verdicts) {
  size_t pass = 0, fail = 0, missing = 0, added = 0;
  for (const Verdict& v : verdicts) {
    switch (v.status) {
      case VerdictStatus::kPass: ++pass; break;
      case VerdictStatus::kFail: ++fail; break;
      case VerdictStatus::kMissing: ++missing; break;
      case VerdictStatus::kNew: ++added; break;
    }
  }
  std::ostringstream os;
  os << (fail + missing ? "REGRESSION: " : "no regression: ") << pass << " pass, " << fail
     << " fail, " << missing << " missing";
  if (added) os << ", " << added << " new (not in the baseline, not compared)";
  return os.str();
}

}  // namespace maglev::reports
