#include "reports/regression.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "common/errors.h"
#include "io/atomic_file.h"

namespace maglev::reports {
namespace {

using nlohmann::json;

std::string Format(const std::optional<double>& v) {
  if (!v) return "null";
  std::ostringstream os;
  os << std::setprecision(10) << *v;
  return os.str();
}

}  // namespace

void WriteBaseline(const std::string& path, const std::vector<ResultFile>& results) {
  json j;
  j["format"] = "maglev-baseline-1";
  j["version"] = MAGLEV_VERSION;
  j["results"] = json::array();
  j["quantities"] = json::array();
  for (const ResultFile& r : results) {
    j["results"].push_back({{"file", std::filesystem::path(r.path).filename().string()},
                            {"kind", KindName(r.kind)}, {"command", r.command},
                            {"fnv1a64", r.hash}});
    for (const Quantity& q : ExtractQuantities(r))
      j["quantities"].push_back(
          {{"key", q.key}, {"value", q.value ? json(*q.value) : json(nullptr)}, {"unit", q.unit}});
  }
  WriteFileAtomically(path, j.dump(2) + "\n");
}

Baseline LoadBaseline(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot be read (missing baseline file or no permission)");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || j.value("format", std::string()) != "maglev-baseline-1" ||
      !j.contains("quantities") || !j["quantities"].is_array())
    throw InputError(path + ": not a maglev baseline (expected \"format\": \"maglev-baseline-1\" "
                            "and a `quantities` array; write one with maglev report --write-baseline)");
  Baseline b;
  b.file = path;
  for (const json& q : j["quantities"]) {
    if (!q.is_object() || !q.contains("key") || !q["key"].is_string() || !q.contains("value") ||
        !(q["value"].is_number() || q["value"].is_null()))
      throw InputError(path + ": every quantity needs a string `key` and a numeric or null `value`");
    Quantity x{q["key"].get<std::string>(), std::nullopt, q.value("unit", std::string())};
    if (q["value"].is_number()) x.value = q["value"].get<double>();
    b.quantities.push_back(std::move(x));
  }
  return b;
}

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
