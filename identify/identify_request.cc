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

IdentifyOutcome RunIdentify(const IdentifyRequest& request, const std::vector<std::string>& fitted_paths,
                            Progress* progress) {
  IdentifyRequest r = request;
  ExpandTraces(r.in);  // a LabVIEW file of several segments: one trace per segment
  IdentifyOutcome out;
  out.rig = LoadRigWithOptions(r.in);
  const RigDescription& d = out.rig->Description();
  std::vector<TraceData> traces = ReadTraces(r.in, d);
  TraceInputs held_out = r.in;  // read with the same format options, before the fit
  held_out.traces = r.validate_on;
  if (held_out.switch_on.size() != 1) held_out.switch_on.clear();  // per-trace values belong to --trace
  std::vector<TraceData> validation_traces =
      r.validate_on.empty() ? std::vector<TraceData>{} : ReadTraces(held_out, d);

  const TraceIdentifyOptions io = IdentifyOptions(r, d);
  out.result = IdentifyTraces(*out.rig, std::move(traces), io, progress);
  FitReport& report = out.result.report;
  report.command = IdentifyCommandLine(r, io.rtol);
  report.inputs.push_back(r.in.model);
  const std::vector<std::string> trace_files = TraceInputFiles(r.in.traces);
  report.inputs.insert(report.inputs.end(), trace_files.begin(), trace_files.end());
  for (size_t k = 0; k < fitted_paths.size(); ++k) report.fitted_traces.emplace_back(r.in.traces[k], fitted_paths[k]);
  if (!validation_traces.empty()) {
    TraceModelOptions vo = io;
    vo.sensors = out.result.sensors;
    out.validation = ValidateTraces(*out.rig, std::move(validation_traces), vo, out.result.fitted).report;
    out.validation->command = report.command + " (the fitted model validated on the --validate-on traces)";
    out.validation->inputs = report.inputs;
    const std::vector<std::string> held_out_files = TraceInputFiles(r.validate_on);
    out.validation->inputs.insert(out.validation->inputs.end(), held_out_files.begin(), held_out_files.end());
  }
  return out;
}

ValidateOutcome RunValidate(const TraceInputs& given, const std::vector<std::string>& predicted_paths) {
  TraceInputs in = given;
  ExpandTraces(in);  // a LabVIEW file of several segments: one trace per segment
  ValidateOutcome out;
  out.rig = LoadRigWithOptions(in);
  std::vector<TraceData> traces = ReadTraces(in, out.rig->Description());
  const TraceModelOptions vo = ModelOptions(in, out.rig->Description());
  out.result = ValidateTraces(*out.rig, std::move(traces), vo);
  FitReport& report = out.result.report;
  report.command = "maglev validate --model " + in.model + TraceCommandLine(in, vo.rtol);
  report.inputs = {in.model};
  const std::vector<std::string> trace_files = TraceInputFiles(in.traces);
  report.inputs.insert(report.inputs.end(), trace_files.begin(), trace_files.end());
  for (size_t k = 0; k < predicted_paths.size(); ++k) report.fitted_traces.emplace_back(in.traces[k], predicted_paths[k]);
  return out;
}

}  // namespace maglev::identify
