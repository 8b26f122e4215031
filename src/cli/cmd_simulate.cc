// maglev simulate: a switch-on transient of a jumping-ring model.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "common/errors.h"
#include "common/progress.h"
#include "identify/measurement_noise.h"
#include "io/csv.h"
#include "ring/ring_model.h"
#include "ring/ring_simulation.h"

namespace maglev::cli {
namespace {

struct SimulateOptions {
  std::string model;
  std::optional<double> V_rms;
  double duration = 2.5;
  double rate = 5000.0;
  double rtol = 1e-8;
  double atol = 1e-10;
  std::string method = "adams";
  std::string out;
  std::string supply_trace;
  // Synthetic measurement (identify/measurement_noise.h): noise sd per channel, its seed,
  // the camera rate of z, and the columns written.
  std::string noise, channels;
  uint64_t seed = 1;
  double z_rate = 0.0;
};

void RunSimulate(const SimulateOptions& o) {
  RingModel model = LoadRingModel(o.model);
  if (o.V_rms) model.supply.V_rms = *o.V_rms;
  if (!o.supply_trace.empty()) {
    if (o.V_rms) throw InputError("--V-rms and --supply-trace exclude each other");
    model.supply.measured = LoadSupplyWaveform(o.supply_trace);
  }
  RingSimulationOptions sim;
  sim.duration = o.duration;
  sim.rate = o.rate;
  sim.ode.rtol = o.rtol;
  sim.ode.atol = {o.atol};
  sim.ode.method = o.method == "bdf" ? OdeMethod::kBdf : OdeMethod::kAdams;
  Progress progress("simulate");
  const RingSimulationResult r = SimulateRing(model, sim, &progress);
  const bool measured = !o.noise.empty() || !o.channels.empty() || o.z_rate > 0.0;
  if (!o.out.empty() && !measured) {
    const RingTrace& t = r.trace;
    WriteCsv(o.out, {"t", "v", "i1", "i2", "z", "zdot"}, {t.t, t.v, t.i1, t.i2, t.z, t.zdot},
             {"maglev simulate --model " + o.model + " (V_rms = " + std::to_string(model.supply.V_rms) +
              " V, rtol = " + std::to_string(o.rtol) + ")"});
  }
  if (!o.out.empty() && measured) {
    identify::MeasurementOptions mo;
    if (!o.noise.empty()) mo.noise = identify::ParseChannelValues(o.noise, "--noise");
    mo.seed = o.seed;
    mo.z_rate = o.z_rate;
    std::stringstream ss(o.channels);
    for (std::string c; std::getline(ss, c, ',');)
      if (!c.empty()) mo.channels.push_back(c);
    const identify::MeasuredColumns m = identify::Measure(r.trace, mo);
    WriteCsv(o.out, m.names, m.columns,
             {"maglev simulate --model " + o.model + " (V_rms = " + std::to_string(model.supply.V_rms) +
                  " V, rtol = " + std::to_string(o.rtol) + ")",
              "synthetic measurement: --noise " + (o.noise.empty() ? std::string("none") : o.noise) +
                  " --seed " + std::to_string(o.seed) + " --z-rate " + std::to_string(o.z_rate) +
                  " Hz (empty cell = not sampled)"});
  }
  std::cout << "model " << o.model << ", V_rms = " << model.supply.V_rms << " V, f = "
            << model.supply.f << " Hz, M(z) " << MzKindName(model.mutual_inductance.kind) << "\n"
            << r.Summary();
  if (!o.out.empty()) std::cout << "trace written to " << o.out << " (" << r.trace.t.size() << " rows)\n";
}

}  // namespace

void RegisterSimulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate a switch-on transient of a jumping-ring model (eqs 5-7 of Maximov et al. 2020)\n"
      "with SUNDIALS CVODES. The ring starts at rest on the coil (z = 0); lift-off and landing\n"
      "are events. Prints lift-off time, peak height, the mean height over the last 6 supply\n"
      "cycles, the energy balance and solver statistics. Exit 1 if the solver fails.");
  cmd->add_option("--model", o->model, "Model file (TOML, system = \"thomson_ring\")")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--V-rms", o->V_rms, "Supply RMS voltage, V (default: the model file's)")
      ->check(CLI::Range(0.0, 1e5));
  cmd->add_option("--duration", o->duration, "Simulated time, s")->check(CLI::Range(1e-6, 1e4))
      ->capture_default_str();
  cmd->add_option("--rate", o->rate, "Output sample rate of the trace, Hz")
      ->check(CLI::Range(1.0, 1e7))->capture_default_str();
  cmd->add_option("--rtol", o->rtol, "CVODES relative tolerance")->check(CLI::Range(1e-14, 1e-2))
      ->capture_default_str();
  cmd->add_option("--atol", o->atol, "CVODES absolute tolerance (A, m, m/s alike)")
      ->check(CLI::Range(1e-20, 1.0))->capture_default_str();
  cmd->add_option("--method", o->method,
                  "Integrator: adams (Adams-Moulton, non-stiff, no Jacobian) or bdf (BDF with the\n"
                  "exact Jacobian of the templated model)")
      ->check(CLI::IsMember({"adams", "bdf"}))->capture_default_str();
  cmd->add_option("--supply-trace", o->supply_trace,
                  "Drive the coil with the measured voltage of a trace CSV (columns t, v; linear\n"
                  "interpolation) instead of the model's sinusoid; --duration must not exceed it")
      ->check(CLI::ExistingFile);
  cmd->add_option("--noise", o->noise,
                  "add seeded Gaussian noise to the written trace, sd per channel, e.g.\n"
                  "i1=0.05,v=0.2,z=0.001 (V, A, m, m/s)");
  cmd->add_option("--seed", o->seed, "seed of --noise (std::mt19937_64)")->capture_default_str();
  cmd->add_option("--z-rate", o->z_rate,
                  "camera frame rate of z and zdot, Hz (e.g. 120): other rows are left empty")
      ->check(CLI::Range(0.0, 1e7));
  cmd->add_option("--channels", o->channels,
                  "columns to write besides t, e.g. v,i1,z (default: v,i1,i2,z,zdot)");
  cmd->add_option("--out", o->out, "Write the trace as CSV with columns t,v,i1,i2,z,zdot (s, V, A, A, m, m/s)");
  cmd->callback([o] { RunSimulate(*o); });
}

}  // namespace maglev::cli
