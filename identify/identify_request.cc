#include "identify/identify_request.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "common/command_line.h"
#include "common/errors.h"

namespace maglev::identify {
namespace {

// --initial-state: "rest" (the rig's own start), "fit" (every state of the rig) or
// "fit:i1,z" (those states), fitted for each trace.
std::vector<std::string> InitialStates(const std::string& spec, const RigDescription& d) {
  if (spec == "rest") return {};
  if (spec == "fit") {
    std::vector<std::string> all;
    for (const StateInfo& s : d.states) all.push_back(s.name);
    if (all.empty()) throw InputError("--initial-state fit: the " + d.system + " model does not support fitted initial states");
    return all;
  }
  if (spec.rfind("fit:", 0) == 0 && spec.size() > 4) return SplitList(spec.substr(4));
  throw InputError("--initial-state: expected rest, fit or fit:<state>,..., got '" + spec + "'");
}

}  // namespace

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

BoundsMap ParseBounds(const std::string& spec) {
  BoundsMap out;
  for (const std::string& item : SplitList(spec)) {
    const size_t eq = item.find('='), colon = item.find(':', eq == std::string::npos ? 0 : eq);
    double lo = 0, hi = 0;
    bool ok = eq != std::string::npos && colon != std::string::npos && colon > eq;
    if (ok) {
      try {
        lo = std::stod(item.substr(eq + 1, colon - eq - 1));
        hi = std::stod(item.substr(colon + 1));
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) throw InputError("--bounds: expected name=lower:upper, got '" + item + "'");
    out[item.substr(0, eq)] = {lo, hi};
  }
  return out;
}

TraceIdentifyOptions IdentifyOptions(const IdentifyRequest& r, const RigDescription& d) {
  TraceIdentifyOptions io = DefaultIdentifyOptions(d);
  static_cast<TraceModelOptions&>(io) = ModelOptions(r.in, d);
  io.free = SplitList(r.free);
  if (!r.bounds.empty()) io.bounds = ParseBounds(r.bounds);
  io.loss = r.loss;
  io.loss_scale = r.loss_scale;
  io.starts = r.starts;
  io.seed = r.seed;
  io.threads = r.threads;
  io.max_iterations = r.max_iterations;
  io.initial_state = InitialStates(r.initial_state, d);
  if (r.profile) {
    std::vector<std::string> names = SplitList(*r.profile);
    if (names.size() == 1 && names[0] == "all") names = io.free;
    else if (std::find(names.begin(), names.end(), "all") != names.end())
      throw InputError("--profile: 'all' stands alone (every free parameter); got '" + *r.profile + "'");
    io.profile.parameters = names;
    io.profile.points = r.profile_points;
    io.profile.max_steps = r.profile_steps;
  }
  return io;
}

std::string IdentifyCommandLine(const IdentifyRequest& r, double rtol) {
  std::ostringstream os;
  os << "maglev identify --model " << r.in.model << " --free " << r.free;
  if (!r.bounds.empty()) os << " --bounds " << r.bounds;
  if (r.loss != "none") os << " --loss " << r.loss << " --loss-scale " << Exact(r.loss_scale);
  if (r.starts > 1) os << " --starts " << r.starts << " --seed " << r.seed;
  if (r.initial_state != "rest") os << " --initial-state " << r.initial_state;
  if (r.profile)
    os << " --profile " << *r.profile << " --profile-points " << r.profile_points << " --profile-steps "
       << r.profile_steps;
  os << " --max-iterations " << r.max_iterations << " --threads " << r.threads
     << TraceCommandLine(r.in, rtol);
  for (const std::string& t : r.validate_on) os << " --validate-on " << t;
  return os.str();
}

namespace {

// Where the rig's default rtol limits the fitted values (the integration check,
// docs/identification.md) and no --rtol was given: fits again at rtol / 100, from the same
// starts, while the optimum's shift stays above the limit and rtol / 100 >= 1e-12. A refit is
// kept only if its shift fell at least threefold (the integration error was what limited the
// fit); else, or if it fails, the fit before it is reported: the cost is then rough at that
// scale, as the warning says. A note says what was done. A given --rtol is kept, with the warning.
void TightenWhileIntegrationLimited(const IdentifyRequest& r, Rig& rig, const std::vector<TraceData>& raw,
                                    TraceIdentifyOptions* io, TraceIdentifyResult* result, Progress* progress) {
  if (r.in.rtol) return;
  auto shift = [](const TraceIdentifyResult& f) { return f.report.integration_shift.value_or(0.0); };
  std::ostringstream steps;
  steps.precision(2);
  steps << "rtol " << io->rtol << ": " << shift(*result);
  const double first = io->rtol;
  std::string outcome;
  while (shift(*result) > kIntegrationShiftLimit && HundredfoldTighter(io->rtol) >= 1e-12) {
    TraceIdentifyOptions tighter = *io;
    tighter.rtol = HundredfoldTighter(io->rtol);
    TraceIdentifyResult again;
    try {
      again = IdentifyTraces(rig, raw, tighter, progress);
    } catch (const SolverError& e) {
      outcome = "; the fit at rtol " + Exact(tighter.rtol) + " failed (" + e.what() + "), so the fit at rtol " +
                Exact(io->rtol) + " is reported";
      break;
    }
    steps << ", rtol " << tighter.rtol << ": " << shift(again);
    if (!(3.0 * shift(again) <= shift(*result))) {
      outcome = "; the shift did not fall with the tolerance, so the cost is rough at that scale and the fit at rtol " +
                Exact(io->rtol) + " is reported";
      for (IdentifiabilityWarning& w : result->report.identifiability)
        if (w.kind == "integration_error")
          w.remedy = "a fit at rtol " + Exact(tighter.rtol) + " moved as far (see the note): treat the fitted values "
                     "as uncertain by about that many standard errors beyond their standard errors";
      break;
    }
    *io = tighter;
    *result = std::move(again);
  }
  if (io->rtol == first && outcome.empty()) return;
  rig.SetRtol(io->rtol);  // the reported fit's, for what the caller simulates next
  result->report.notes.push_back("the rig's default rtol " + Exact(first) +
                                 " may limit the fitted values (the integration check's shift of the optimum, in "
                                 "standard errors: " + steps.str() + "), so the traces were fitted again at a "
                                 "tighter rtol" + (outcome.empty() ? "; the fit at rtol " + Exact(io->rtol) +
                                 " is reported" : outcome));
}

}  // namespace

IdentifyOutcome RunIdentify(const IdentifyRequest& r, const std::vector<std::string>& fitted_paths,
                            Progress* progress) {
  IdentifyOutcome out;
  out.rig = LoadRigWithOptions(r.in);
  const RigDescription& d = out.rig->Description();
  std::vector<TraceData> traces = ReadTraces(r.in, d);
  TraceInputs held_out = r.in;  // read with the same format options, before the fit
  held_out.traces = r.validate_on;
  if (held_out.switch_on.size() != 1) held_out.switch_on.clear();  // per-trace values belong to --trace
  std::vector<TraceData> validation_traces =
      r.validate_on.empty() ? std::vector<TraceData>{} : ReadTraces(held_out, d);

  TraceIdentifyOptions io = IdentifyOptions(r, d);
  const std::vector<TraceData> raw = traces;  // for a refit at a tighter rtol
  out.result = IdentifyTraces(*out.rig, std::move(traces), io, progress);
  TightenWhileIntegrationLimited(r, *out.rig, raw, &io, &out.result, progress);
  FitReport& report = out.result.report;
  report.command = IdentifyCommandLine(r, io.rtol);
  report.inputs.push_back(r.in.model);
  report.inputs.insert(report.inputs.end(), r.in.traces.begin(), r.in.traces.end());
  for (size_t k = 0; k < fitted_paths.size(); ++k) report.fitted_traces.emplace_back(r.in.traces[k], fitted_paths[k]);
  if (!validation_traces.empty()) {
    TraceModelOptions vo = io;
    vo.sensors = out.result.sensors;
    out.validation = ValidateTraces(*out.rig, std::move(validation_traces), vo, out.result.fitted).report;
    out.validation->command = report.command + " (the fitted model validated on the --validate-on traces)";
    out.validation->inputs = report.inputs;
    out.validation->inputs.insert(out.validation->inputs.end(), r.validate_on.begin(), r.validate_on.end());
  }
  return out;
}

ValidateOutcome RunValidate(const TraceInputs& in, const std::vector<std::string>& predicted_paths) {
  ValidateOutcome out;
  out.rig = LoadRigWithOptions(in);
  std::vector<TraceData> traces = ReadTraces(in, out.rig->Description());
  const TraceModelOptions vo = ModelOptions(in, out.rig->Description());
  out.result = ValidateTraces(*out.rig, std::move(traces), vo);
  FitReport& report = out.result.report;
  report.command = "maglev validate --model " + in.model + TraceCommandLine(in, vo.rtol);
  report.inputs = {in.model};
  report.inputs.insert(report.inputs.end(), in.traces.begin(), in.traces.end());
  for (size_t k = 0; k < predicted_paths.size(); ++k) report.fitted_traces.emplace_back(in.traces[k], predicted_paths[k]);
  return out;
}

}  // namespace maglev::identify
