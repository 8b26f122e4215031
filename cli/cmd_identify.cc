// maglev identify: fit the parameters of any registered rig's model jointly to measured traces
// (identify/trace_identification.h); the rigs' own options come from their descriptions.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/commands.h"
#include "common/errors.h"
#include "common/progress.h"
#include "identify/measurement_noise.h"
#include "identify/trace_identification.h"
#include "io/output_set.h"
#include "io/csv.h"
#include "io/trace_reader.h"
#include "rig/registry.h"
#include "results/results_json.h"

namespace maglev::cli {
namespace {

struct IdentifyCliOptions {
  std::string model;
  std::vector<std::string> traces;
  std::string free, bounds, noise;
  std::string loss = "none";
  double loss_scale = 3.0;
  int starts = 1;
  uint64_t seed = 1;
  int threads = 2;
  int max_iterations = 50;
  std::optional<double> rtol;  // default: the rig's
  std::map<std::string, std::vector<double>> rig_options;  // by option name; empty: not given
  std::string delimiter = "auto", columns;  // how the trace files are written
  bool decimal_comma = false, bridge_gaps = false, force = false;
  std::string json, out_model, fitted_traces;
};

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// "R1=5:20,beta=0.1:1" → {R1: (5, 20), beta: (0.1, 1)}.
identify::BoundsMap ParseBounds(const std::string& spec) {
  identify::BoundsMap out;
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

// The command line as run, with every option that changes the result (rtol: the one used).
std::string CommandLine(const IdentifyCliOptions& o, double rtol) {
  std::ostringstream os;
  os.precision(17);
  os << "maglev identify --model " << o.model;
  for (const std::string& t : o.traces) os << " --trace " << t;
  os << " --free " << o.free;
  if (!o.bounds.empty()) os << " --bounds " << o.bounds;
  if (!o.noise.empty()) os << " --noise " << o.noise;
  if (o.loss != "none") os << " --loss " << o.loss << " --loss-scale " << o.loss_scale;
  if (o.starts > 1) os << " --starts " << o.starts << " --seed " << o.seed;
  if (o.delimiter != "auto") os << " --delimiter " << o.delimiter;
  if (o.decimal_comma) os << " --decimal-comma";
  if (!o.columns.empty()) os << " --columns " << o.columns;
  if (o.bridge_gaps) os << " --bridge-gaps";
  if (o.force) os << " --force";
  os << " --max-iterations " << o.max_iterations << " --rtol " << rtol << " --threads " << o.threads;
  for (const auto& [name, values] : o.rig_options) {
    if (values.empty()) continue;
    os << " --" << name << " ";
    for (size_t k = 0; k < values.size(); ++k) os << (k ? "," : "") << values[k];
  }
  return os.str();
}

// The outputs asked for: the results JSON (--json), the fitted model file (--out-model) and
// <trace stem>_fit.csv of each trace's fitted model (--fitted-traces DIR).
std::string FittedTracePath(const IdentifyCliOptions& o, size_t k) {
  const std::string stem = std::filesystem::path(o.traces[k]).stem().string();
  return (std::filesystem::path(o.fitted_traces) / (stem + "_fit.csv")).string();
}

// Checks every output path before the fit starts.
void ExpectOutputs(const IdentifyCliOptions& o, OutputSet* outputs) {
  if (!o.json.empty()) outputs->Expect("--json", o.json);
  if (!o.out_model.empty()) outputs->Expect("--out-model", o.out_model);
  if (o.fitted_traces.empty()) return;
  outputs->Expect("--fitted-traces", o.fitted_traces, OutputSet::Kind::kFolder);
  for (size_t k = 0; k < o.traces.size(); ++k)
    outputs->Expect("--fitted-traces (for " + o.traces[k] + ")", FittedTracePath(o, k),
                    OutputSet::Kind::kFileInFolder);
}

// Writes them all together.
void WriteOutputs(const IdentifyCliOptions& o, const Rig& rig,
                  const identify::TraceIdentifyResult& r, OutputSet* outputs) {
  if (!o.json.empty()) outputs->Add(o.json, ToJsonText(r.report));
  if (!o.out_model.empty())
    outputs->Add(o.out_model, rig.FormatModel(r.fitted, {"fitted by " + r.report.command}));
  for (size_t k = 0; k < o.traces.size() && !o.fitted_traces.empty(); ++k) {
    const identify::FittedTrace& f = r.fitted_traces[k];
    outputs->Add(FittedTracePath(o, k), FormatCsv(f.names, f.columns,
                                                  {"fitted model at the rows of " + o.traces[k], r.report.command}));
#include "results/results_json.h"
  }
  outputs->Commit();
  if (!o.json.empty()) std::cout << "results written to " << o.json << "\n";
  if (!o.out_model.empty()) std::cout << "fitted model written to " << o.out_model << "\n";
  for (size_t k = 0; k < o.traces.size() && !o.fitted_traces.empty(); ++k)
    std::cout << "fitted trace written to " << FittedTracePath(o, k) << "\n";
}

void RunIdentify(const IdentifyCliOptions& o) {
  std::vector<std::string> inputs = o.traces;
  inputs.push_back(o.model);
  OutputSet outputs(inputs);
  ExpectOutputs(o, &outputs);
  std::unique_ptr<Rig> rig = LoadRig(o.model);
  const RigDescription& d = rig->Description();
  for (const auto& [name, values] : o.rig_options) {
    if (values.empty()) continue;
    const bool own = std::any_of(d.options.begin(), d.options.end(),
                                 [&](const RigOptionInfo& i) { return i.name == name; });
    if (!own) {
      std::string owners;
      for (const RigEntry& e : RegisteredRigs())
        for (const RigOptionInfo& i : e.description.options)
          if (i.name == name) owners += (owners.empty() ? "" : ", ") + e.description.system;
      throw InputError("--" + name + " applies to " + owners + " models only (" + o.model + " is " +
                       d.system + ")");
    }
    rig->SetOption(name, values);
  }
  TraceFormat format;
  const std::map<std::string, char> delimiters = {{"auto", '\0'}, {"comma", ','}, {"semicolon", ';'}, {"tab", '\t'}};
  format.dialect.delimiter = delimiters.at(o.delimiter);
  format.dialect.decimal_comma = o.decimal_comma;
  if (!o.columns.empty()) format.columns = ParseColumnSources(o.columns);
  format.bridge_gaps = o.bridge_gaps;
  format.force = o.force;
  std::vector<TraceData> traces;
  for (const std::string& path : o.traces) traces.push_back(ReadTrace(path, d, format));

  identify::TraceIdentifyOptions io = identify::DefaultIdentifyOptions(d);
  io.free = SplitList(o.free);
  if (!o.bounds.empty()) io.bounds = ParseBounds(o.bounds);
  if (!o.noise.empty()) io.noise = identify::ParseChannelValues(o.noise, "--noise");
  io.loss = o.loss;
  io.loss_scale = o.loss_scale;
  io.starts = o.starts;
  io.seed = o.seed;
  io.threads = o.threads;
  io.max_iterations = o.max_iterations;
  if (o.rtol) io.rtol = *o.rtol;

  Progress progress("identify");
  identify::TraceIdentifyResult r = identify::IdentifyTraces(*rig, std::move(traces), io, &progress);
  r.report.command = CommandLine(o, io.rtol);
  r.report.inputs.push_back(o.model);
  r.report.inputs.insert(r.report.inputs.end(), o.traces.begin(), o.traces.end());
  for (size_t k = 0; k < o.traces.size() && !o.fitted_traces.empty(); ++k)
    r.report.fitted_traces.emplace_back(o.traces[k], FittedTracePath(o, k));
  std::cout << r.report.Summary() << "wall time " << r.report.seconds << " s\n";
  WriteOutputs(o, *rig, r, &outputs);
}

}  // namespace

void RegisterIdentify(CLI::App& app) {
  auto o = std::make_shared<IdentifyCliOptions>();
  std::string systems, columns, parameters, fitted;
  for (const RigEntry& e : RegisteredRigs()) {
    const RigDescription& d = e.description;
    systems += (systems.empty() ? "" : ", ") + d.system;
    columns += "\n  " + d.system + ": " + d.input + " (drives the model)";
    fitted += "\n  " + d.system + ": t";
    for (const OutputInfo& out : d.outputs) {
      if (out.measurable) columns += ", " + out.name;
      fitted += "," + out.name;
    }
    parameters += "\n  " + d.system + ": " + d.parameters_help;
  }
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Identify a rig's parameters (" + systems + ") from measured traces: a joint weighted\n"
      "least-squares fit of all traces with the model in the loop, exact gradients from\n"
      "CVODES-integrated forward sensitivities, log parametrisation and bounds, optional robust\n"
      "loss and seeded parallel multi-start. Reports standard errors, correlations and\n"
      "identifiability warnings. A ring trace starts at switch-on with the ring resting on the\n"
      "coil; a tuned_lc trace on the equilibrium orbit, driven by its measured e.\n"
      "Exit 1 if the fit does not converge, 2 for bad input.");
  cmd->add_option("--model", o->model, "model file (starting values and fixed parameters)")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--trace", o->traces,
                  "trace CSV: t, the rig's input and any of its channels (fitted); empty cells\n"
                  "= not sampled. Repeat for a joint fit. Columns:" + columns)
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--free", o->free,
                  "comma-separated parameters to fit:" + parameters +
                      "\n  and for any measured channel X its sensor: X.gain (default range 0.5..2) and\n"
                      "  X.offset (in X's unit; default range +- its largest |value|), e.g. z.offset")
      ->required();
  cmd->add_option("--bounds", o->bounds, "bounds name=lower:upper,... (default start/100 to start*100)");
  cmd->add_option("--noise", o->noise,
                  "noise sd per channel, e.g. i1=0.05,z=0.001 (A, m); unlisted channels are\n"
                  "estimated from 4th differences of the data and reported");
  cmd->add_option("--loss", o->loss, "robust loss on the weighted residuals")
      ->check(CLI::IsMember({"none", "huber", "cauchy"}))->capture_default_str();
  cmd->add_option("--loss-scale", o->loss_scale, "where the robust loss departs from quadratic, in sigmas")
      ->check(CLI::Range(1e-6, 1e6))->capture_default_str();
  cmd->add_option("--starts", o->starts, "number of starts (the model file, then seeded perturbations)")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the multi-start perturbations")->capture_default_str();
  cmd->add_option("--threads", o->threads, "worker threads")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--max-iterations", o->max_iterations, "Levenberg-Marquardt iterations per start")
      ->check(CLI::Range(1, 10000))->capture_default_str();
  std::string rtols;
  for (const RigEntry& e : RegisteredRigs()) {
    std::ostringstream os;
    os << e.description.system << " " << e.description.rtol;
    rtols += (rtols.empty() ? "" : ", ") + os.str();
  }
  cmd->add_option("--rtol", o->rtol, "CVODES relative tolerance (states and sensitivities); default " + rtols)
      ->check(CLI::Range(1e-12, 1e-3));
  for (const RigEntry& e : RegisteredRigs()) {
    for (const RigOptionInfo& info : e.description.options) {
      if (o->rig_options.count(info.name)) continue;  // an option two rigs share
      CLI::Option* opt = cmd->add_option("--" + info.name, o->rig_options[info.name],
                                         e.description.system + ": " + info.help)
                             ->check(CLI::Range(info.lower, info.upper));
      if (info.per_trace) opt->delimiter(',');
      else opt->expected(1);
    }
  }
  cmd->add_option("--delimiter", o->delimiter,
                  "cell separator of the trace files (auto: the most frequent of , ; tab in the header)")
      ->check(CLI::IsMember({"auto", "comma", "semicolon", "tab"}))->capture_default_str();
  cmd->add_flag("--decimal-comma", o->decimal_comma, "numbers in the trace files are written 3,14");
  cmd->add_option("--columns", o->columns,
                  "read a column from another header, with its unit: t=Time:ms,i1=I_coil,z=height:mm\n"
                  "(headers may also carry units themselves: 't [ms]', 'i1 (mA)')");
  cmd->add_flag("--bridge-gaps", o->bridge_gaps,
                "interpolate the measured input across gaps in t (missing rows) instead of\n"
                "refusing the trace; residuals are only where measured");
  cmd->add_flag("--force", o->force, "fit a trace whose time span is implausible for the rig");
  cmd->add_option("--json", o->json, "write the results JSON here (atomically)");
  cmd->add_option("--out-model", o->out_model, "write the fitted model file here");
  cmd->add_option("--fitted-traces", o->fitted_traces,
                  "write <trace>_fit.csv of the fitted model at every row of each trace into this\n"
                  "directory, with columns" + fitted);
  cmd->callback([o] { RunIdentify(*o); });
}

}  // namespace maglev::cli
