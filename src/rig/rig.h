// The rig interface: what a rig (the jumping ring, the tuned-LC suspension, a test rig) tells
// the generic machinery — the trace reader, the trace-identification engine (identify/) and
// the command line. A rig describes its parameters, its measured input, its outputs and its
// options, and simulates an experiment with the forward sensitivities of its outputs; the
// engine never names a rig. How to add one: docs/architecture.md.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rig/trace.h"

namespace maglev {

// How a free parameter is searched: θ = log p (p > 0, relative steps) or θ = p.
enum class FitCoordinate { kLog, kLinear };

// A fittable parameter of a rig's model.
struct ParameterSlot {
  ParameterSlot(int slot_, std::string name_, std::string unit_,
                FitCoordinate coordinate_ = FitCoordinate::kLog,
                std::optional<std::pair<double, double>> bounds_ = std::nullopt)
      : slot(slot_), name(std::move(name_)), unit(std::move(unit_)), coordinate(coordinate_),
        bounds(bounds_) {}
  int slot = 0;       // the rig's own index of the parameter
  std::string name;   // as in the model file and --free: "R1", "L_inf", ...
  std::string unit;   // SI
  FitCoordinate coordinate = FitCoordinate::kLog;
  // The search box when --bounds does not give one (its physically meaningful range); absent:
  // the engine's default (identify/parameter_bounds.h).
  std::optional<std::pair<double, double>> bounds;
};

// dp/dθ of a parameter with value p in its fit coordinate.
inline double ParameterScale(FitCoordinate c, double p) { return c == FitCoordinate::kLog ? p : 1.0; }

// The free parameters at one point of a fit: which, and their physical values; and, for a
// trace that starts mid-run (--initial-state fit), initial states given in place of the rig's
// own start (RigDescription::states index, value), each free in its own unit (θ = x0). The
// sensitivity columns of an OutputRun follow this order: the slots, then the initial states.
struct FreeParameters {
  std::vector<ParameterSlot> slots;
  std::vector<double> values;
  std::vector<std::pair<size_t, double>> initial;
  size_t size() const { return slots.size() + initial.size(); }
};

// A column of the rig's simulated trace (after t), in CSV order.
struct OutputInfo {
  std::string name, unit;
  bool measurable = true;  // a channel a trace can measure and a fit can use (not the input)
  // The physical range of the channel on any rig of this kind, in `unit`, generous but under a
  // thousandth of its next prefix: a value outside is a wrong unit (mm read as m, mA as A) or a
  // corrupt cell, and the trace reader refuses it with the unit that fits.
  std::pair<double, double> range{-1e9, 1e9};
};

// A state of the rig's model, for an initial state fitted per trace (--initial-state fit).
struct StateInfo {
  std::string name, unit;
  int measured_by = -1;  // the output that reads the state itself, or -1
  int rate_of = -1;      // the output whose time derivative the state is, or -1
};

// A rig-specific option of `maglev identify` (--gap-offset, --V-rms-per-trace, ...).
struct RigOptionInfo {
  std::string name;  // the option without its dashes
  std::string unit;
  std::string help;
  bool per_trace = false;  // one value per trace (else exactly one value)
  double lower = -1e300, upper = 1e300;  // the accepted range of each value
};

// What is known of a rig without a model file: for --help, the trace reader and the registry.
struct RigDescription {
  std::string system;           // the model file's `system`: "thomson_ring"
  std::string input;            // the measured input column that drives the model: "v"
  std::string input_unit;       // its SI unit: "V"
  bool input_required = false;  // a trace without it is an error
  double max_span = 100.0;      // [s] the longest plausible trace (a longer one needs --force)
  std::vector<OutputInfo> outputs;
  std::vector<StateInfo> states;  // empty: its initial state cannot be fitted
  std::vector<RigOptionInfo> options;
  std::string parameters_help;  // the names --free accepts, for --help
  // Defaults of the fit: the integrator's rtol and Ceres' stopping tolerances (trace_least_squares.h).
  double rtol = 1e-6;
  double function_tolerance = 1e-6, parameter_tolerance = 1e-8, gradient_tolerance = 1e-10;
  // Simulate without sensitivities gives bit for bit the outputs of Simulate with them (the
  // sensitivities do not steer the integrator): a profile point's solve then evaluates a trial
  // point with the cheaper forward run alone (TraceCost's cheap_trials).
  bool forward_run_is_exact = false;
};

// Simulated outputs at the requested times, ∂output/∂θ_j of the free parameters in their fit
// coordinates, and the outputs' time derivatives (for a channel delay, y(t − d): ∂/∂d = −ẏ).
struct OutputRun {
  size_t num_outputs = 0, num_free = 0;
  std::vector<double> values;         // output c at time k: values[num_outputs k + c]
  std::vector<double> sensitivities;  // ∂ of that by θ_j: [(num_outputs k + c) num_free + j]
  // dy_c/dt at time k, laid out as values, whenever sensitivities were asked for (even with no
  // free parameter); exact for the measurable outputs (the others may be 0).
  std::vector<double> rates;
  double Value(size_t k, size_t c) const { return values[num_outputs * k + c]; }
  double Rate(size_t k, size_t c) const { return rates[num_outputs * k + c]; }
  // nullptr when no column was asked for (num_free == 0).
  const double* Sensitivity(size_t k, size_t c) const {
    return num_free == 0 ? nullptr : &sensitivities[(num_outputs * k + c) * num_free];
  }
};

// A rig with its model loaded. Const methods are called from several threads at once.
class Rig {
 public:
  virtual ~Rig() = default;
  virtual const RigDescription& Description() const = 0;
  virtual const std::string& ModelFile() const = 0;
  // The parameters this model can fit (they may depend on the model's variant) and their
  // values in the model file.
  virtual std::vector<ParameterSlot> Parameters() const = 0;
  virtual double Value(int slot) const = 0;
  // The model's variant where it changes the parameters ("M(z) exponential"), or "".
  virtual std::string Variant() const { return ""; }

  // Sets an option of Description().options (one value, or one per trace). InputError for
  // a value out of range.
  virtual void SetOption(const std::string& name, const std::vector<double>& values) = 0;
  // Checks and prepares the traces before a fit (e.g. smooths a measured supply, sets the
  // tolerances from a run at the model's values), appending notes. InputError naming the
  // trace for one the rig cannot use; SolverError if the model cannot be simulated.
  virtual void Prepare(std::vector<TraceData>& traces, double rtol,
                       std::vector<std::string>* notes) = 0;
  // After Prepare: the relative tolerance of later Simulate calls, the absolute ones scaled with
  // it (the engine's check of the fit's integration error at a tighter one).
  virtual void SetRtol(double rtol) = 0;
  // "" if the model with `p` is physical (the fit rejects a step otherwise), else why.
  virtual std::string CheckValues(const FreeParameters& p) const = 0;
  // The trace's experiment with `p`: every output at `times` (non-decreasing, from the trace's
  // first row), with the sensitivities and rates if asked; from p.initial where given, else
  // from the rig's own start. SolverError if the integration fails.
  virtual OutputRun Simulate(const TraceData& trace, const FreeParameters& p,
                             const std::vector<double>& times, bool sensitivities) const = 0;
  // For --initial-state fit (Description().states not empty), after Prepare: the rig's own
  // state at the first row of `trace` with the model's values (from rest, on its orbit), and
  // the range of each state where the model holds (the box of a fitted initial state).
  virtual std::vector<double> InitialState(const TraceData& /*trace*/) const { return {}; }
  virtual std::vector<std::pair<double, double>> StateRanges(const TraceData& /*trace*/) const { return {}; }
  // The model file with `p` (--out-model); `header` lines become comments.
  virtual std::string FormatModel(const FreeParameters& p,
                                  const std::vector<std::string>& header) const = 0;

  // Advice beyond "fix one of them" and "also measure X" for undetermined parameters.
  virtual std::string ExtraRemedy(size_t /*traces*/) const { return ""; }
  // Appended to the note on a channel's noise estimated from the data.
  virtual std::string NoiseCaveat() const { return ""; }
};

}  // namespace maglev
