#include "fuzz/reader_checks.h"

#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "fuzz/non_finite.h"
#include "inductance/geometry.h"
#include "io/csv.h"
#include "io/mat_file.h"
#include "io/trace_reader.h"
#include "reports/quantities.h"
#include "reports/result_file.h"
#include "reports/tolerances.h"
#include "results/results_json.h"
#include "rig/registry.h"
#include "ring/ring_model.h"
#include "tuned_lc/model.h"

namespace maglev::fuzz {
namespace {

std::string FiniteList(const std::string& what, const std::vector<double>& values) {
  for (size_t k = 0; k < values.size(); ++k)
    if (!std::isfinite(values[k])) return what + "[" + std::to_string(k) + "] = " + std::to_string(values[k]);
  return "";
}

std::string FiniteRig(const std::string& path) {
  const std::unique_ptr<Rig> rig = LoadRig(path);
  for (const ParameterSlot& slot : rig->Parameters())
    if (!std::isfinite(rig->Value(slot.slot))) return "parameter " + slot.name + " is not finite";
  return NonFiniteToken(rig->FormatModel({}, {}));
}

}  // namespace

std::string ReadAnyModel(const std::string& path) { return FiniteRig(path); }

std::string ReadRingModel(const std::string& path) {
  const std::string formatted = NonFiniteToken(FormatRingModel(LoadRingModel(path)));
  return formatted.empty() ? FiniteRig(path) : "formatted model: " + formatted;
}

std::string ReadLcModel(const std::string& path) {
  const std::string formatted = NonFiniteToken(FormatTunedLcModel(LoadTunedLcModel(path)));
  return formatted.empty() ? FiniteRig(path) : "formatted model: " + formatted;
}

std::string ReadGeometry(const std::string& path) {
  const CoilRingGeometry g = LoadGeometry(path);
  std::vector<double> values = {g.coil.r, g.coil.h, g.coil.w, g.coil.N, g.ring.r, g.ring.h, g.ring.w, g.ring.N};
  if (g.core) values.insert(values.end(), {g.core->R, g.core->mu_r, g.core->sigma, g.core->f});
  return FiniteList("geometry value", values);
}

namespace {

std::string FiniteTrace(const TraceData& trace) {
  std::string problem = FiniteList("t", trace.t);
  if (trace.input && problem.empty()) {
    problem = FiniteList("input v", trace.input->v);
    for (double time : {trace.t.front(), 0.5 * (trace.t.front() + trace.t.back()), trace.t.back()})
      if (problem.empty() && !std::isfinite(trace.input->Evaluate(time)))
        problem = "the input's interpolant is not finite at t = " + std::to_string(time);
  }
  for (const MeasuredChannel& c : trace.channels) {
    if (problem.empty()) problem = FiniteList("channel " + c.name, c.values);
    if (problem.empty()) problem = FiniteList("sigma of " + c.name, {c.sigma});
  }
  return problem;
}

}  // namespace

std::string ReadRingTrace(const std::string& path) {
  return FiniteTrace(ReadTrace(path, FindRig("thomson_ring").description));
}

std::string ReadLcTrace(const std::string& path) {
  return FiniteTrace(ReadTrace(path, FindRig("tuned_lc").description));
}

namespace {

TraceFormat WithColumns(const std::string& spec, std::optional<double> sample_time = std::nullopt) {
  TraceFormat f;
  f.columns = ParseColumnSources(spec);
  f.sample_time = sample_time;
  return f;
}

}  // namespace

std::string ReadHeaderlessTrace(const std::string& path) {
  return FiniteTrace(ReadTrace(path, FindRig("ball_levitator").description, WithColumns("t=1,r=2,y=3,u=4,i=5")));
}

std::string ReadLvmTrace(const std::string& path) {
  const RigDescription& ball = FindRig("ball_levitator").description;
  std::string problem;
  for (const std::string& trace : ExpandTrace(path))
    if (problem.empty()) problem = FiniteTrace(ReadTrace(trace, ball, WithColumns("r=Reference,y=Sensor,u=Control,i=Current")));
  return problem;
}

std::string ReadMatTrace(const std::string& path) {
  const RigDescription& ball = FindRig("ball_levitator").description;
  const CsvTable table = ReadMatTable(path, {"t"});
  if (table.Find("data.t")) return FiniteTrace(ReadTrace(path, ball, WithColumns("t=data.t,r=data.r,y=data.y,u=data.u,i=data.i")));
  if (table.Find("result[1]"))
    return FiniteTrace(ReadTrace(path, ball, WithColumns("r=result[1]:mm,y=result[2],u=result[3],i=result[4]:mA", 0.01)));
  return FiniteTrace(ReadTrace(path, ball));
}

Reader CurveReader(const std::string& x, const std::string& y) {
  return [x, y](const std::string& path) {
    const CsvTable table = ReadCsv(path);
    for (size_t c : {table.Require(x), table.Require(y)}) {
      const std::string problem = FiniteList("column " + table.names[c], table.Values(c));
      if (!problem.empty()) return problem;
    }
    return std::string();
  };
}

std::string ReadResultsJson(const std::string& path) {
  for (const reports::Quantity& q : reports::ExtractQuantities(reports::LoadResultFile(path)))
    if (q.value && !std::isfinite(*q.value)) return "quantity " + q.key + " is not finite";
  return "";
}

std::string ReadBaselineJson(const std::string& path) {
  for (const BaselineQuantity& q : ReadBaseline(path).quantities)
    if (q.value && !std::isfinite(*q.value)) return "quantity " + q.key + " is not finite";
  return "";
}

std::string ReadTolerances(const std::string& path) {
  reports::Tolerances tolerances = reports::Tolerances::Defaults();
  tolerances.LoadOverrides(path);
  for (const reports::ToleranceRule& rule : tolerances.rules())
    if (!(rule.tolerance.absolute >= 0.0 && std::isfinite(rule.tolerance.absolute) &&
          rule.tolerance.relative >= 0.0 && std::isfinite(rule.tolerance.relative)))
      return "rule '" + rule.pattern + "' (" + rule.origin + ") has a tolerance " + rule.tolerance.Describe();
  return "";
}

}  // namespace maglev::fuzz
