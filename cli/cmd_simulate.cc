// maglev simulate: a switch-on transient of a jumping-ring model, or a run of a tuned-LC rig.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "common/command_line.h"
#include "cli/commands.h"
#include "cli/validators.h"
#include "cli/output_paths.h"
#include "common/errors.h"
#include "common/progress.h"
#include "ball_levitator/ball_experiment.h"
#include "identify/measurement_noise.h"
#include "io/csv.h"
#include "io/csv_writer.h"
#include "io/model_system.h"
#include "io/trace_reader.h"
#include "rig/registry.h"
#include "ring/ring_model.h"
#include "ring/ring_simulation.h"
#include "tuned_lc/model.h"
#include "tuned_lc/simulation.h"

namespace maglev::cli {
namespace {

struct SimulateOptions {
  std::string model;
  std::optional<double> V_rms;
  std::optional<double> duration;  // default 2.5 s (ring), 0.4 s (tuned_lc)
  std::optional<double> rate;      // default 5000 Hz (ring), 40 f (tuned_lc)
  double rtol = 1e-8;
  double atol = 1e-10;
  std::string method;  // "": dop853, or adams with --supply-trace (see --method)
  std::string out;
  std::string supply_trace;
  // Synthetic measurement (identify/measurement_noise.h): noise sd per channel, its seed,
  // the camera rate of z, and the columns written.
  std::string noise, channels;
  uint64_t seed = 1;
  double z_rate = 0.0;
  // tuned_lc only.
  std::optional<double> gap_offset;
  bool uncontrolled = false;
  bool force = false;  // run a duration or sample count implausible for the rig
};

// The columns of a ring trace (s, V, A, A, m, m/s), in RingSample's order.
const std::vector<std::string> kRingColumns = {"t", "v", "i1", "i2", "z", "zdot"};

// The most samples a run writes without --force (a 2.5 s ring run at 5 kHz writes 12 501).
constexpr double kMaxPlausibleSamples = 2e6;

// InputError, before the run, for a duration longer than a plausible experiment of `system`
// (its identify limit on a trace's span, RigDescription::max_span) or more than
// kMaxPlausibleSamples rows, unless --force: a 2.5 s run typed as 2500 would take hours.
void CheckWorkload(const SimulateOptions& o, const std::string& system, double duration, double rate) {
  if (o.force) return;
  const double max_span = FindRig(system).description.max_span;
  std::ostringstream os;
  if (duration > max_span) {
    os << "--duration " << duration << " s is longer than a plausible " << system << " experiment ("
       << max_span << " s; was it given in ms?); give --force to run it";
    throw InputError(os.str());
  }
  if (duration * rate > kMaxPlausibleSamples) {
    os << "--duration " << duration << " s at --rate " << rate << " Hz is " << duration * rate
       << " samples, more than " << kMaxPlausibleSamples << "; give --force to run it";
    throw InputError(os.str());
  }
}

bool Measured(const SimulateOptions& o) {
  return !o.noise.empty() || !o.channels.empty() || o.z_rate > 0.0;
}

// The synthetic-measurement options (identify/measurement_noise.h) of --noise, --seed,
// --z-rate and --channels.
identify::MeasurementOptions MeasurementFromCli(const SimulateOptions& o) {
  identify::MeasurementOptions mo;
  if (!o.noise.empty()) mo.noise = identify::ParseChannelValues(o.noise, "--noise");
  mo.seed = o.seed;
  mo.z_rate = o.z_rate;
  std::stringstream ss(o.channels);
  for (std::string c; std::getline(ss, c, ',');)
    if (!c.empty()) mo.channels.push_back(c);
  return mo;
}

// The command as the user could retype it, with every option that changes the trace:
// `run` holds the rig's own options, e.g. " --duration 2.5 --rate 5000 --rtol 1e-08".
std::string CommandLine(const SimulateOptions& o, const std::string& run) {
  std::string c = "command: maglev simulate --model " + o.model + run;
  if (!o.noise.empty()) c += " --noise " + o.noise;
  if (Measured(o)) c += " --seed " + std::to_string(o.seed);
  if (o.z_rate > 0.0) c += " --z-rate " + Exact(o.z_rate);
  if (!o.channels.empty()) c += " --channels " + o.channels;
  return c;
}

// The --out file of a run, written row by row as the samples come (memory flat in the
// duration): the simulated columns, or with --noise/--z-rate/--channels the synthetic
// measurement made of them, with the run's description (`comments`) and the measurement's.
class TraceOutput {
 public:
  // `columns`: t and the rig's simulated channels, in MeasurementStream's order.
  TraceOutput(const SimulateOptions& o, const std::vector<std::string>& columns, std::vector<std::string> comments,
              std::optional<identify::MeasurementStream> measurement)
      : measurement_(std::move(measurement)) {
    if (measurement_)
      comments.push_back("synthetic measurement: --noise " + (o.noise.empty() ? std::string("none") : o.noise) +
                         " --seed " + std::to_string(o.seed) + " --z-rate " + Exact(o.z_rate) +
                         " Hz (empty cell = not sampled)");
    writer_ = std::make_unique<CsvWriter>(o.out, measurement_ ? measurement_->names() : columns, comments);
  }
  TraceOutput(const TraceOutput&) = delete;  // emit_ holds `this`
  TraceOutput& operator=(const TraceOutput&) = delete;
  void Row(const double* row) {
    if (measurement_)
      measurement_->Push(row, emit_);
    else
      writer_->Row(row);
  }
  void Commit() {
    if (measurement_) measurement_->Finish(emit_);
    writer_->Commit();
  }
  size_t rows() const { return writer_->rows(); }

 private:
  std::optional<identify::MeasurementStream> measurement_;
  std::unique_ptr<CsvWriter> writer_;
  identify::MeasurementStream::Emit emit_ = [this](const double* row) { writer_->Row(row); };
};

// `maglev simulate` for a tuned_lc model: SimulateTunedLc sampled at --rate (an integer
// multiple of f, at least 10 f so the carrier is resolved), columns t, e, i, x.
void RunSimulateTunedLc(const SimulateOptions& o) {
  if (o.V_rms || !o.supply_trace.empty())
    throw InputError(o.model + ": --V-rms and --supply-trace apply to thomson_ring models only");
  const identify::MeasurementOptions measurement = MeasurementFromCli(o);
  const TunedLcModel model = LoadTunedLcModel(o.model);
  const double f = model.nominal.f;
  const double rate = o.rate.value_or(40.0 * f);
  const double per_period = rate / f;
  const long spp = std::lround(per_period);
  if (per_period < 10.0 * (1.0 - 1e-9)) {
    std::ostringstream os;
    os << "--rate " << rate << " Hz does not resolve the " << f << " Hz carrier of " << o.model
       << ": give at least 10 samples per period (--rate >= " << 10.0 * f << ")";
    throw InputError(os.str());
  }
  if (std::fabs(per_period - static_cast<double>(spp)) > 1e-9 * per_period) {
    std::ostringstream os;
    os << "--rate " << rate << " Hz must be an integer multiple of the supply frequency " << f
       << " Hz (samples at a fixed phase of each period)";
    throw InputError(os.str());
  }
  TunedLcSimOptions sim;
  sim.duration = o.duration.value_or(0.4);
  CheckWorkload(o, "tuned_lc", sim.duration, rate);
  if (o.gap_offset) sim.initial_gap_offset = *o.gap_offset;
  sim.samples_per_period = static_cast<int>(spp);
  std::optional<TunedLcGains> gains;
  if (!o.uncontrolled) gains = model.gains;
  std::ostringstream what;
  what << "maglev simulate --model " << o.model << " (tuned_lc, "
       << (o.uncontrolled ? "uncontrolled" : "controller of the model file") << ", gap offset "
       << sim.initial_gap_offset << " m, " << rate << " Hz)";
  std::ostringstream run;
  run << " --duration " << Exact(sim.duration) << " --rate " << Exact(rate) << " --gap-offset "
      << Exact(sim.initial_gap_offset) << (o.uncontrolled ? " --uncontrolled" : "");
  const std::vector<std::string> comments = {what.str(), CommandLine(o, run.str())};
  // Streamed to the file as the samples come, as for the ring.
  sim.keep_trace = false;
  std::unique_ptr<TraceOutput> out;
  if (!o.out.empty()) {
    std::optional<identify::MeasurementStream> m;
    if (Measured(o)) m = identify::MeasurementStream::TunedLc(measurement, TunedLcSampleCount(model.nominal, sim), rate);
    out = std::make_unique<TraceOutput>(o, std::vector<std::string>{"t", "e", "i", "x"}, comments, std::move(m));
  }
  double peak = 0.0;
  long samples = 0;
  SimulateTunedLc(model.nominal, gains, sim, [&](const TunedLcSample& s) {
    peak = std::max(peak, std::fabs(s.x - model.nominal.x_e));
    ++samples;
    const double row[4] = {s.t, s.e, s.i, s.x};
    if (out) out->Row(row);
  });
  if (out) out->Commit();
  std::cout << what.str() << "\n  duration " << sim.duration << " s, " << samples
            << " samples; peak |x - x_e| = " << peak << " m\n";
  if (!o.out.empty()) std::cout << "trace written to " << o.out << " (" << samples << " rows)\n";
}

// `maglev simulate` for a ball_levitator model: the model file's experiment in closed loop
// with its controller, logged at the controller's sample instants: t, r, y, u, i, x.
void RunSimulateBall(const SimulateOptions& o) {
  if (o.V_rms || !o.supply_trace.empty() || o.gap_offset || o.uncontrolled || o.z_rate > 0.0 || o.rate)
    throw InputError(o.model + ": --V-rms, --supply-trace, --gap-offset, --uncontrolled, --z-rate and --rate "
                     "do not apply to ball_levitator models (rows are the controller's samples)");
  const BallModel model = LoadBallModel(o.model);
  BallExperimentOptions sim;
  sim.duration = o.duration.value_or(model.experiment.duration);
  CheckWorkload(o, "ball_levitator", sim.duration, 1.0 / model.controller.Ts);
  if (!o.noise.empty()) sim.noise = identify::ParseChannelValues(o.noise, "--noise");
  sim.seed = o.seed;
  sim.rtol = o.rtol;
  const std::vector<std::string> all = {"r", "y", "u", "i", "x"};
  std::vector<std::string> channels;
  std::stringstream ss(o.channels);
  for (std::string c; std::getline(ss, c, ',');) {
    if (c.empty()) continue;
    if (std::find(all.begin(), all.end(), c) == all.end())
      throw InputError("--channels: ball_levitator has no column '" + c + "' (r, y, u, i, x)");
    channels.push_back(c);
  }
  if (channels.empty()) channels = all;
  const BallTrace t = SimulateBallExperiment(model, sim);
  const std::string what = "maglev simulate --model " + o.model + " (ball_levitator, controller of the model file, Ts = " +
                           Exact(model.controller.Ts) + " s)";
  const std::string run = " --duration " + Exact(sim.duration) + " --rtol " + Exact(o.rtol);
  std::vector<std::string> names = {"t"};
  std::vector<std::vector<double>> columns = {t.t};
  for (const std::string& c : channels) {
    names.push_back(c);
    columns.push_back(c == "r" ? t.r : c == "y" ? t.y : c == "u" ? t.u : c == "i" ? t.i : t.x);
  }
  std::vector<std::string> comments = {what, CommandLine(o, run)};
  if (!o.noise.empty()) comments.push_back("synthetic measurement: --noise " + o.noise + " (y in the loop, before the ADC)");
  if (!o.out.empty()) WriteCsv(o.out, names, columns, comments);
  double lo = t.x.front(), hi = t.x.front(), umax = 0.0;
  for (double x : t.x) lo = std::min(lo, x), hi = std::max(hi, x);
  for (double u : t.u) umax = std::max(umax, std::fabs(u));
  std::cout << what << "\n  duration " << sim.duration << " s, " << t.t.size() << " samples; gap " << lo << " to "
            << hi << " m; peak |u| = " << umax << " V\n";
  if (!o.out.empty()) std::cout << "trace written to " << o.out << " (" << t.t.size() << " rows)\n";
}

void RunSimulate(const SimulateOptions& o) {
  CheckOutputPaths({o.model, o.supply_trace}, {{"--out", o.out}});
  const std::string system = ReadModelSystem(o.model);
  if (system == "tuned_lc") return RunSimulateTunedLc(o);
  if (system == "ball_levitator") return RunSimulateBall(o);
  if (o.gap_offset || o.uncontrolled)
    throw InputError("--gap-offset and --uncontrolled apply to tuned_lc models only");
  RingModel model = LoadRingModel(o.model);
  if (o.V_rms) model.supply.V_rms = *o.V_rms;
  if (!o.supply_trace.empty()) {
    if (o.V_rms) throw InputError("--V-rms and --supply-trace exclude each other");
    model.supply.measured = ReadInputWaveform(o.supply_trace, "v");
  }
  RingSimulationOptions sim;
  sim.duration = o.duration.value_or(2.5);
  sim.rate = o.rate.value_or(5000.0);
  CheckWorkload(o, "thomson_ring", sim.duration, sim.rate);
  sim.ode.rtol = o.rtol;
  sim.ode.atol = {o.atol};
  // A measured supply is interpolated linearly: its kinks at every sample escape DOP853's
  // 8th-order error estimate (9x Adams' error at the same rtol, docs/ring_simulation.md).
  const std::string method = !o.method.empty() ? o.method : o.supply_trace.empty() ? "dop853" : "adams";
  sim.integrator = method == "dop853" ? RingIntegrator::kDop853 : RingIntegrator::kCvodes;
  sim.ode.method = method == "bdf" ? OdeMethod::kBdf : OdeMethod::kAdams;
  const identify::MeasurementOptions measurement = MeasurementFromCli(o);  // bad input before the run
  const std::string what = "maglev simulate --model " + o.model + " (V_rms = " + Exact(model.supply.V_rms) +
                           " V, rtol = " + Exact(o.rtol) + ")";
  std::string run = o.supply_trace.empty() ? " --V-rms " + Exact(model.supply.V_rms)
                                           : " --supply-trace " + o.supply_trace;
  run += " --duration " + Exact(sim.duration) + " --rate " + Exact(sim.rate) + " --rtol " + Exact(o.rtol) +
         " --atol " + Exact(o.atol) + " --method " + method;
  const std::vector<std::string> comments = {what, CommandLine(o, run)};
  // The trace (or the synthetic measurement made of it) is streamed to the file as it is
  // computed: memory flat in the duration.
  sim.keep_trace = false;
  std::unique_ptr<TraceOutput> out;
  if (!o.out.empty()) {
    std::optional<identify::MeasurementStream> m;
    const long last = RingLastSample(sim);
    if (Measured(o))
      m = identify::MeasurementStream::Ring(measurement, static_cast<size_t>(last) + 1,
                                            static_cast<double>(last) / RingSampleTime(sim, last));
    out = std::make_unique<TraceOutput>(o, kRingColumns, comments, std::move(m));
  }
  Progress progress("simulate");
  const RingSimulationResult r =
      SimulateRing(model, sim, &progress, out ? [&out](const RingSample& s) {
        const double row[6] = {s.t, s.v, s.i1, s.i2, s.z, s.zdot};
        out->Row(row);
      } : RingSampleSink());
  if (out) out->Commit();
  std::cout << "model " << o.model << ", V_rms = " << model.supply.V_rms << " V, f = "
            << model.supply.f << " Hz, M(z) " << MzKindName(model.mutual_inductance.kind) << "\n"
            << r.Summary();
  if (!o.out.empty()) std::cout << "trace written to " << o.out << " (" << r.samples << " rows)\n";
}

}  // namespace

void RegisterSimulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate a switch-on transient of a jumping-ring model (eqs 5-7 of Maximov et al. 2020)\n"
      "with DOP853 (or CVODES: --method adams|bdf). The ring starts at rest on the coil (z = 0);\n"
      "lift-off and landing are events. Prints lift-off time, peak height, the mean height over\n"
      "the last 6 supply cycles, the energy balance and solver statistics. For a tuned_lc\n"
      "model (Jin & Higuchi 1996): the nonlinear circuit and body from the equilibrium orbit,\n"
      "with the model file's controller unless --uncontrolled. For a ball_levitator model: the\n"
      "model file's [experiment] reference in closed loop with its digital controller, logged at\n"
      "its sample instants (t, r, y, u, i, x). Exit 1 if the solver fails.");
  cmd->add_option("--model", o->model, "Model file (TOML, system = \"thomson_ring\", \"tuned_lc\" or \"ball_levitator\")")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--V-rms", o->V_rms, "Supply RMS voltage, V (default: the model file's)")
      ->check(Within(0.0, 1e5));
  cmd->add_option("--duration", o->duration, "Simulated time, s (default 2.5; tuned_lc 0.4; ball_levitator: its [experiment] duration)")
      ->check(Within(1e-6, 1e4));
  cmd->add_option("--rate", o->rate,
                  "Output sample rate of the trace, Hz (default 5000; tuned_lc: 40 f, and it must be\n"
                  "an integer multiple of f, at least 10 f; identify interpolates e by a cubic\n"
                  "spline, whose error (5/384)(2 pi f / rate)^4 of the carrier wants >= 40 f)")
      ->check(Within(1.0, 1e7));
  cmd->add_option("--rtol", o->rtol, "relative tolerance of the integrator")->check(Within(1e-14, 1e-2))
      ->capture_default_str();
  cmd->add_option("--atol", o->atol, "absolute tolerance of the integrator (A, m, m/s alike)")
      ->check(Within(1e-20, 1.0))->capture_default_str();
  cmd->add_option("--method", o->method,
                  "Integrator: dop853 (explicit Runge-Kutta 8(5,3) with 7th-order dense output,\n"
                  "non-stiff), adams (CVODES Adams-Moulton, non-stiff, no Jacobian) or bdf (CVODES\n"
                  "BDF with the exact Jacobian of the templated model, for stiff rigs). Default:\n"
                  "dop853, or adams with --supply-trace (a linearly interpolated waveform's kinks\n"
                  "escape dop853's error estimate)")
      ->check(CLI::IsMember({"dop853", "adams", "bdf"}));
  cmd->add_flag("--force", o->force,
                "run a --duration longer than a plausible experiment of the rig (the span identify\n"
                "accepts without --force) or of more than 2e6 samples");
  cmd->add_option("--supply-trace", o->supply_trace,
                  "Drive the coil with the measured voltage of a trace CSV (columns t, v; linear\n"
                  "interpolation) instead of the model's sinusoid; --duration must not exceed it")
      ->check(CLI::ExistingFile);
  cmd->add_option("--noise", o->noise,
                  "add seeded Gaussian noise to the written trace, sd per channel, e.g.\n"
                  "i1=0.05,v=0.2,z=0.001 (V, A, m, m/s); tuned_lc: e, i, x (V, A, m); ball_levitator:\n"
                  "y (V, the sensor's, entering the loop before the ADC), i (A), x (m)");
  cmd->add_option("--seed", o->seed, "seed of --noise (std::mt19937_64)")->capture_default_str();
  cmd->add_option("--z-rate", o->z_rate,
                  "thomson_ring: camera frame rate of z and zdot, Hz (e.g. 120): other rows are left\n"
                  "empty")
      ->check(Within(0.0, 1e7));
  cmd->add_option("--channels", o->channels,
                  "columns to write besides t, e.g. v,i1,z (default: v,i1,i2,z,zdot; tuned_lc: e,i,x;\n"
                  "ball_levitator: r,y,u,i,x)");
  cmd->add_option("--gap-offset", o->gap_offset,
                  "tuned_lc: initial gap x(0) - x_e, m (default 1e-6); the circuit starts on its\n"
                  "equilibrium orbit")
      ->check(Within(-1.0, 1.0));
  cmd->add_flag("--uncontrolled", o->uncontrolled,
                "tuned_lc: constant supply amplitude E_e (no current feedback)");
  cmd->add_option("--out", o->out,
                  "Write the trace as CSV with columns t,v,i1,i2,z,zdot (s, V, A, A, m, m/s); for a\n"
                  "tuned_lc model t,e,i,x (s, V, A, m), e = E(t) sin(wt) the supply voltage. Rows are\n"
                  "written as they are computed (memory does not grow with --duration) into a temporary\n"
                  "beside the file, renamed when the run has succeeded; numbers in their shortest form\n"
                  "that reads back exactly");
  cmd->callback([o] { RunSimulate(*o); });
}

}  // namespace maglev::cli
