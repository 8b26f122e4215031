// maglev identify: fit the parameters of a jumping-ring or tuned-LC model jointly to measured traces.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/commands.h"
#include "common/errors.h"
#include "common/progress.h"
#include "identify/lc_identification.h"
#include "identify/measurement_noise.h"
#include "identify/ring_identification.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/model_system.h"
#include "results/results_json.h"
#include "ring/ring_model.h"
#include "tuned_lc/model.h"

namespace maglev::cli {
namespace {

struct IdentifyCliOptions {
  std::string model;
  std::vector<std::string> traces;
  std::vector<double> V_rms_per_trace;
  std::string free, bounds, noise;
  std::string loss = "none";
  double loss_scale = 3.0;
  int starts = 1;
  uint64_t seed = 1;
  int threads = 2;
  int max_iterations = 50;
  std::optional<double> rtol;  // default 1e-6 (ring), 1e-8 (tuned_lc)
  std::optional<double> gap_offset;  // tuned_lc only
  double v_smoothing = 10.0;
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
std::map<std::string, std::pair<double, double>> ParseBounds(const std::string& spec) {
  std::map<std::string, std::pair<double, double>> out;
  for (const std::string& item : SplitList(spec)) {
    const size_t eq = item.find('='), colon = item.find(':');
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

std::string CommandLine(const IdentifyCliOptions& o) {
  std::ostringstream os;
  os << "maglev identify --model " << o.model;
  for (const std::string& t : o.traces) os << " --trace " << t;
  for (double v : o.V_rms_per_trace) os << " --V-rms-per-trace " << v;
  os << " --free " << o.free;
  if (!o.bounds.empty()) os << " --bounds " << o.bounds;
  if (!o.noise.empty()) os << " --noise " << o.noise;
  if (o.loss != "none") os << " --loss " << o.loss << " --loss-scale " << o.loss_scale;
  if (o.starts > 1) os << " --starts " << o.starts << " --seed " << o.seed;
  if (o.gap_offset) os << " --gap-offset " << *o.gap_offset;
  return os.str();
}

// A tuned_lc model (identify/lc_identification.h): traces with t, e, i and/or x.
// Records the command and inputs of the run in its report and prints its summary.
void RecordAndPrint(const IdentifyCliOptions& o, FitReport& report) {
  report.command = CommandLine(o);
  report.inputs.push_back(o.model);
  report.inputs.insert(report.inputs.end(), o.traces.begin(), o.traces.end());
  std::cout << report.Summary() << "wall time " << report.seconds << " s\n";
}

// The options both rigs' fits share: the free parameters, bounds, noise and the search
// (identify/trace_least_squares.h). Options: RingIdentifyOptions or LcIdentifyOptions.
template <typename Options>
void SetShared(const IdentifyCliOptions& o, Options* io) {
  io->free = SplitList(o.free);
  if (!o.bounds.empty()) io->bounds = ParseBounds(o.bounds);
  if (!o.noise.empty()) io->noise = identify::ParseChannelValues(o.noise, "--noise");
  io->loss = o.loss;
  io->loss_scale = o.loss_scale;
  io->starts = o.starts;
  io->seed = o.seed;
  io->threads = o.threads;
  io->max_iterations = o.max_iterations;
}

// Writes what was asked for: the results JSON (--json) with every start's outcome under
// "starts", the fitted model file (--out-model, from `model_text`), and <trace stem>_fit.csv of
// each trace's fitted model (--fitted-traces DIR; `columns[k]` for trace k, named `names`).
void WriteOutputs(const IdentifyCliOptions& o, const FitReport& report,
                  const std::function<std::string()>& model_text,
                  const std::vector<std::string>& names,
                  const std::vector<std::vector<std::vector<double>>>& columns) {
  if (!o.json.empty()) {
    WriteFileAtomically(o.json, ToJsonText(report));
    std::cout << "results written to " << o.json << "\n";
  }
  if (!o.out_model.empty()) {
    WriteFileAtomically(o.out_model, model_text());
    std::cout << "fitted model written to " << o.out_model << "\n";
  }
  if (!o.fitted_traces.empty()) {
    std::filesystem::create_directories(o.fitted_traces);
    for (size_t k = 0; k < o.traces.size(); ++k) {
      const std::string stem = std::filesystem::path(o.traces[k]).stem().string();
      const std::string out = (std::filesystem::path(o.fitted_traces) / (stem + "_fit.csv")).string();
      WriteCsv(out, names, columns[k], {"fitted model at the rows of " + o.traces[k], report.command});
      std::cout << "fitted trace written to " << out << "\n";
    }
  }
}

void RunIdentifyTunedLc(const IdentifyCliOptions& o) {
  if (!o.V_rms_per_trace.empty())
    throw InputError(o.model + ": --V-rms-per-trace applies to thomson_ring models only (a "
                     "tuned_lc trace is driven by its measured e)");
  const TunedLcModel model = LoadTunedLcModel(o.model);
  std::vector<identify::LcTraceData> traces;
  for (const std::string& path : o.traces) traces.push_back(identify::LoadLcTrace(path));
  identify::LcIdentifyOptions io;
  SetShared(o, &io);
  if (o.gap_offset) io.initial_gap_offset = *o.gap_offset;
  if (o.rtol) io.rtol = *o.rtol;
  Progress progress("identify");
  identify::LcIdentifyResult r = identify::IdentifyTunedLc(model, std::move(traces), io, &progress);
  RecordAndPrint(o, r.report);
  std::vector<std::vector<std::vector<double>>> columns;
  for (const auto& f : r.fitted_traces) columns.push_back({f.t, f.e, f.i, f.x});
  WriteOutputs(o, r.report, [&] { return FormatTunedLcModel(r.fitted, {"fitted by " + r.report.command}); },
               {"t", "e", "i", "x"}, columns);
}

void RunIdentify(const IdentifyCliOptions& o) {
  const std::string system = ReadModelSystem(o.model);
  if (system == "tuned_lc") return RunIdentifyTunedLc(o);
  if (o.gap_offset) throw InputError("--gap-offset applies to tuned_lc models only");
  const RingModel model = LoadRingModel(o.model);
  if (!o.V_rms_per_trace.empty() && o.V_rms_per_trace.size() != o.traces.size())
    throw InputError("--V-rms-per-trace: give one value per --trace (" +
                     std::to_string(o.traces.size()) + ")");
  std::vector<identify::RingTraceData> traces;
  for (size_t k = 0; k < o.traces.size(); ++k) {
    identify::RingTraceData t = identify::LoadRingTrace(o.traces[k]);
    if (!o.V_rms_per_trace.empty()) {
      if (t.v) t.notes.push_back(t.file + ": driven by its measured v; --V-rms-per-trace ignored");
      else t.V_rms = o.V_rms_per_trace[k];
    }
    traces.push_back(std::move(t));
  }
  identify::RingIdentifyOptions io;
  SetShared(o, &io);
  io.ode.rtol = o.rtol.value_or(1e-6);
  io.v_cutoff_harmonic = o.v_smoothing;
  Progress progress("identify");
  identify::RingIdentifyResult r = identify::IdentifyRing(model, std::move(traces), io, &progress);
  RecordAndPrint(o, r.report);
  std::vector<std::vector<std::vector<double>>> columns;
  for (const RingTrace& f : r.fitted_traces) columns.push_back({f.t, f.v, f.i1, f.i2, f.z, f.zdot});
  WriteOutputs(o, r.report, [&] { return FormatRingModel(r.fitted, {"fitted by " + r.report.command}); },
               {"t", "v", "i1", "i2", "z", "zdot"}, columns);
}

}  // namespace

void RegisterIdentify(CLI::App& app) {
  auto o = std::make_shared<IdentifyCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify",
      "Identify ring parameters from measured switch-on transients: a joint weighted\n"
      "least-squares fit of all traces with the model (eqs 5-7) in the loop, exact gradients\n"
      "from CVODES-integrated forward sensitivities, log parametrisation and bounds, optional\n"
      "robust loss and seeded parallel multi-start. Reports standard errors, correlations and\n"
      "identifiability warnings. Each trace starts at switch-on with the ring resting on the\n"
      "coil. A tuned_lc model is fitted to traces with columns t, e (the measured supply,\n"
      "which drives the model), i and/or x; --free any of R,C,L_inf,k1,k2,m,K_s.\n"
      "Exit 1 if the fit does not converge, 2 for bad input.");
  cmd->add_option("--model", o->model, "model file (starting values and fixed parameters)")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--trace", o->traces,
                  "trace CSV: t and any of v (drives the model), i1, i2, z (fitted); empty cells\n"
                  "= not sampled. Repeat for a joint fit")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--V-rms-per-trace", o->V_rms_per_trace,
                  "supply V_rms of each trace, V, for traces without a v column (one per --trace)")
      ->delimiter(',');
  cmd->add_option("--free", o->free,
                  "comma-separated parameters to fit: R1,l1,R2,l2,m,beta and alpha1,alpha2,beta1,\n"
                  "beta2 (exponential M) or gamma,delta (semi_empirical M); tuned_lc: R,C,L_inf,\n"
                  "k1,k2,m,K_s")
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
  cmd->add_option("--rtol", o->rtol,
                  "CVODES relative tolerance (states and sensitivities); default 1e-6, tuned_lc 1e-8")
      ->check(CLI::Range(1e-12, 1e-3));
  cmd->add_option("--gap-offset", o->gap_offset,
                  "tuned_lc: initial gap x - x_e at the trace's first row, m (default 1e-6, as\n"
                  "simulate); the circuit starts on its equilibrium orbit")
      ->check(CLI::Range(-1.0, 1.0));
  cmd->add_option("--v-smoothing", o->v_smoothing,
                  "cutoff of the zero-phase smoother of the measured v, as a multiple of the supply\n"
                  "frequency (0: drive the model with the raw samples)")
      ->check(CLI::Range(0.0, 1e4))->capture_default_str();
  cmd->add_option("--json", o->json, "write the results JSON here (atomically)");
  cmd->add_option("--out-model", o->out_model, "write the fitted model file here");
  cmd->add_option("--fitted-traces", o->fitted_traces,
                  "write <trace>_fit.csv of the fitted model at every row of each trace into this\n"
                  "directory (thomson_ring: t,v,i1,i2,z,zdot; tuned_lc: t,e,i,x)");
  cmd->callback([o] { RunIdentify(*o); });
}

}  // namespace maglev::cli
