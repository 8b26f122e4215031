// The Python module `maglev` (docs/python.md): the verbs of the command line over the same
// library functions and the same result writers, with NumPy arrays for traces and curves.
// Errors: maglev.InputError (bad input; the CLI's exit 2) and maglev.JobFailed (a failed job;
// exit 1), both maglev.Error, with the CLI's message. Long calls release the GIL and stop on
// Ctrl-C (KeyboardInterrupt) at the engine's next progress report.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "common/command_line.h"
#include "common/errors.h"
#include "common/progress.h"
#include "design/gain_design.h"
#include "design/identified_sets.h"
#include "design/verify.h"
#include "identify/curve_fits.h"
#include "identify/identify_request.h"
#include "identify/measurement_noise.h"
#include "identify/solver_log.h"
#include "inductance/geometry.h"
#include "inductance/geometry_curve.h"
#include "inductance/z_grid.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/model_sensors.h"
#include "io/model_system.h"
#include "io/trace_reader.h"
#include "reports/report.h"
#include "results/results_json.h"
#include "results/results_text.h"
#include "rig/registry.h"
#include "ring/ring_equilibrium.h"
#include "ring/ring_model.h"
#include "ring/ring_simulation.h"
#include "tuned_lc/characteristic.h"
#include "tuned_lc/model.h"
#include "tuned_lc/simulation.h"
#include "tuned_lc/static_state.h"

namespace py = pybind11;

namespace maglev::python {
namespace {

// ---------------------------------------------------------------------------------------
// Arrays: a result's vector becomes the NumPy array's buffer (moved, not copied).

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;  // any numeric array-like

py::array_t<double> ToArray(std::vector<double>&& values) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), owner);
}

std::vector<double> ToVector(const py::handle& values, const std::string& what) {
  const Doubles a = Doubles::ensure(values);
  if (!a) {
    PyErr_Clear();
    throw InputError(what + ": expected an array of numbers");
  }
  if (a.ndim() != 1) throw InputError(what + ": expected a 1-D array, got " + std::to_string(a.ndim()) + "-D");
  return std::vector<double>(a.data(), a.data() + a.size());
}

// ---------------------------------------------------------------------------------------
// Files the module writes for the library (an edited model, traces given as arrays, results
// given as objects): a scratch folder of this process, removed when it exits.

class ScratchFiles {
 public:
  ~ScratchFiles() {
    std::error_code ignored;
    if (!dir_.empty()) std::filesystem::remove_all(dir_, ignored);
  }
  // A new file `stem`-N`extension` holding `text`.
  std::string Write(const std::string& stem, const std::string& extension, const std::string& text) {
    if (dir_.empty()) {
      dir_ = std::filesystem::temp_directory_path() / ("maglev-python-" + std::to_string(getpid()));
      std::filesystem::create_directories(dir_);
    }
    const std::string path = (dir_ / (stem + "-" + std::to_string(++count_) + extension)).string();
    WriteFileAtomically(path, text);
    return path;
  }

 private:
  std::filesystem::path dir_;
  int count_ = 0;
};
ScratchFiles& Scratch() {
  static ScratchFiles files;
  return files;
}

// ---------------------------------------------------------------------------------------
// Long calls: the job runs on a worker thread with the GIL released, while the calling thread
// waits and checks for Ctrl-C every 50 ms (PyErr_CheckSignals, the GIL taken back for it).
// On Ctrl-C the caller raises KeyboardInterrupt at once and `stopped()` turns true: a job with
// progress reports (ring simulate, identify, design, report) stops at its next report (within
// about 0.1 s plus one solver iteration), an equilibrium scan after the current voltage; a core
// call without reports (M(z), the tuned-LC run, verification, a curve fit, roots) runs to its
// end in the background and its result is dropped. A job owns its inputs (captured by value):
// the caller does not wait for it. The module joins such threads when Python exits.

using Stopped = std::function<bool()>;

std::mutex& AbandonedMutex() {
  static std::mutex m;
  return m;
}
std::vector<std::thread>& Abandoned() {  // workers of interrupted calls, joined at exit
  static std::vector<std::thread> threads;
  return threads;
}
void JoinAbandoned() {
  py::gil_scoped_release release;
  std::vector<std::thread> threads;
  {
    std::lock_guard<std::mutex> lock(AbandonedMutex());
    threads.swap(Abandoned());
  }
  for (std::thread& t : threads) t.join();
}

// A pending Ctrl-C of the calling thread (consumed: KeyboardInterrupt is raised by RunReleased).
bool CtrlC() {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return false;
  PyErr_Clear();
  return true;
}

template <class Job>
auto RunReleased(Job job) -> decltype(job(Stopped{})) {
  using R = decltype(job(Stopped{}));
  struct Shared {
    std::mutex m;
    std::condition_variable cv;
    bool done = false;
    std::optional<R> result;
    std::exception_ptr error;
    std::atomic<bool> stop{false};
  };
  auto shared = std::make_shared<Shared>();
  std::thread worker([shared, job = std::move(job)]() mutable {
    std::optional<R> result;
    std::exception_ptr error;
    try {
      result.emplace(job([shared] { return shared->stop.load(); }));
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(shared->m);
    shared->result = std::move(result);
    shared->error = error;
    shared->done = true;
    shared->cv.notify_all();
  });
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::unique_lock<std::mutex> lock(shared->m);
    while (!shared->cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return shared->done; })) {
      lock.unlock();
      interrupted = CtrlC();
      lock.lock();
      if (interrupted) break;
    }
  }
  if (interrupted) {
    shared->stop = true;
    {
      std::lock_guard<std::mutex> lock(AbandonedMutex());
      Abandoned().push_back(std::move(worker));
    }
    // Named, so that it is told from a bare KeyboardInterrupt noticed after a call.
    PyErr_SetString(PyExc_KeyboardInterrupt, "maglev: interrupted (Ctrl-C)");
    throw py::error_already_set();
  }
  worker.join();
  if (shared->error) std::rethrow_exception(shared->error);
  return std::move(*shared->result);
}

// ---------------------------------------------------------------------------------------
// Results: the JSON the CLI writes (same writer), its keys as attributes.

class Result {
 public:
  Result(std::string kind, std::string json, std::string summary)
      : kind_(std::move(kind)), json_(std::move(json)), summary_(std::move(summary)) {}
  const std::string& kind() const { return kind_; }
  const std::string& ToJson() const { return json_; }
  const std::string& SummaryText() const { return summary_; }
  py::dict Fields() {
    if (!fields_) fields_ = py::module_::import("json").attr("loads")(json_);
    return *fields_;
  }
  py::object Attribute(const std::string& name) {
    py::dict f = Fields();
    if (!f.contains(name)) throw py::attribute_error("maglev." + kind_ + " result has no field '" + name + "'");
    return f[py::str(name)];
  }
  void Save(const std::string& path) const { WriteFileAtomically(path, json_); }

 private:
  std::string kind_, json_, summary_;
  std::optional<py::dict> fields_;
};

// identify: the result with the fitted model file, the fitted traces and the validation.
class IdentifyResult : public Result {
 public:
  IdentifyResult(const identify::IdentifyOutcome& o, const std::vector<std::string>& traces)
      : Result("identify", ToJsonText(o.result.report), o.result.report.Summary()),
        fitted_model_(o.rig->FormatModel(o.result.fitted, {"fitted by " + o.result.report.command}) +
                      FormatSensorsTable(o.result.sensors)) {
    for (size_t k = 0; k < o.result.fitted_traces.size(); ++k) {
      const identify::FittedTrace& f = o.result.fitted_traces[k];
      fitted_csv_.push_back(FormatCsv(f.names, f.columns, {"fitted model at the rows of " + traces[k], o.result.report.command}));
      fitted_traces_.push_back(f);
    }
    if (o.validation) validation_ = std::make_shared<Result>("validate", ToJsonText(*o.validation), o.validation->Summary());
  }
  const std::string& FittedModel() const { return fitted_model_; }
  py::list FittedTraces() const {
    py::list out;
    for (const identify::FittedTrace& f : fitted_traces_) {
      py::dict d;
      for (size_t c = 0; c < f.names.size(); ++c) d[py::str(f.names[c])] = ToArray(std::vector<double>(f.columns[c]));
      out.append(d);
    }
    return out;
  }
  const std::vector<std::string>& FittedCsv() const { return fitted_csv_; }
  std::shared_ptr<Result> Validation() const { return validation_; }

 private:
  std::string fitted_model_;
  std::vector<identify::FittedTrace> fitted_traces_;
  std::vector<std::string> fitted_csv_;
  std::shared_ptr<Result> validation_;
};

// validate: the result with the model's prediction of each trace (the CLI's --predicted).
class ValidateResult : public Result {
 public:
  ValidateResult(const identify::TraceIdentifyResult& r, const std::vector<std::string>& traces)
      : Result("validate", ToJsonText(r.report), r.report.Summary()), predicted_(r.fitted_traces) {
    for (size_t k = 0; k < predicted_.size(); ++k)
      predicted_csv_.push_back(FormatCsv(predicted_[k].names, predicted_[k].columns,
                                         {"the model's prediction at the rows of " + traces[k], r.report.command}));
  }
  py::list PredictedTraces() const {
    py::list out;
    for (const identify::FittedTrace& f : predicted_) {
      py::dict d;
      for (size_t c = 0; c < f.names.size(); ++c) d[py::str(f.names[c])] = ToArray(std::vector<double>(f.columns[c]));
      out.append(d);
    }
    return out;
  }
  const std::vector<std::string>& PredictedCsv() const { return predicted_csv_; }

 private:
  std::vector<identify::FittedTrace> predicted_;
  std::vector<std::string> predicted_csv_;
};

// ---------------------------------------------------------------------------------------
// Models: a model file with its parameters by the papers' symbols (Rig::Parameters), editable.

class Model {
 public:
  explicit Model(std::string path) : path_(std::move(path)), rig_(LoadRig(path_)) {}
  static Model FromToml(const std::string& text) { return Model(Scratch().Write("model", ".toml", text)); }

  std::string System() const { return rig_->Description().system; }
  const std::string& File() const { return path_; }
  py::dict Parameters() const {
    py::dict d;
    for (const ParameterSlot& s : rig_->Parameters()) d[py::str(s.name)] = Value(s);
    return d;
  }
  py::dict Units() const {
    py::dict d;
    for (const ParameterSlot& s : rig_->Parameters()) d[py::str(s.name)] = s.unit;
    return d;
  }
  double Get(const std::string& name) const { return Value(Slot(name)); }
  // InputError for an unknown name or a value the rig rejects (CheckValues' reason).
  void Set(const std::string& name, double value) {
    const ParameterSlot slot = Slot(name);
    std::map<std::string, double> edited = edits_;
    edited[name] = value;
    if (const std::string why = rig_->CheckValues(Edits(edited)); !why.empty())
      throw InputError(path_ + ": " + name + " = " + std::to_string(value) + ": " + why);
    edits_ = std::move(edited);
    edited_path_.clear();
  }
  std::string ToToml() const {
    return rig_->FormatModel(Edits(edits_), {edits_.empty() ? "model " + path_ : "edited in Python from " + path_});
  }
  void Save(const std::string& path) const { WriteFileAtomically(path, ToToml()); }
  // The file a verb reads: the model file itself, or the edited model written once.
  std::string Path() {
    if (edits_.empty()) return path_;
    if (edited_path_.empty()) edited_path_ = Scratch().Write("model", ".toml", ToToml());
    return edited_path_;
  }

 private:
  ParameterSlot Slot(const std::string& name) const {
    std::string known;
    for (const ParameterSlot& s : rig_->Parameters()) {
      if (s.name == name) return s;
      known += (known.empty() ? "" : ", ") + s.name;
    }
    throw InputError(path_ + ": no parameter '" + name + "' in a " + System() + " model (its parameters: " + known + ")");
  }
  double Value(const ParameterSlot& s) const {
    const auto edited = edits_.find(s.name);
    return edited != edits_.end() ? edited->second : rig_->Value(s.slot);
  }
  FreeParameters Edits(const std::map<std::string, double>& edits) const {
    FreeParameters p;
    for (const auto& [name, value] : edits) {
      p.slots.push_back(Slot(name));
      p.values.push_back(value);
    }
    return p;
  }

  std::string path_;
  std::shared_ptr<Rig> rig_;
  std::map<std::string, double> edits_;
  std::string edited_path_;
};

// A model argument: a maglev.Model or a path.
std::string ModelPath(const py::object& model) {
  if (py::isinstance<Model>(model)) return model.cast<Model&>().Path();
  return py::str(py::module_::import("os").attr("fspath")(model));
}

// The CLI's "name=value,..." text of an option given as a dict (`value_text` writes one value,
// numbers as Exact() writes them) or as that text itself; None: "".
template <class ValueText>
std::string DictSpec(const py::object& value, ValueText value_text) {
  if (value.is_none()) return "";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  std::string out;
  for (const auto& [key, v] : value.cast<py::dict>())
    out += (out.empty() ? "" : ",") + py::str(key).cast<std::string>() + "=" + value_text(v);
  return out;
}
// "i1=0.05,z=0.001" from {"i1": 0.05, "z": 0.001}.
std::string ChannelSpec(const py::object& value) {
  return DictSpec(value, [](const py::handle& v) { return Exact(v.cast<double>()); });
}
// "R1=5:20" from {"R1": (5, 20)}.
std::string BoundsSpec(const py::object& value) {
  return DictSpec(value, [](const py::handle& v) {
    const auto range = v.cast<std::pair<double, double>>();
    return Exact(range.first) + ":" + Exact(range.second);
  });
}
// "a,b" from ["a", "b"] or the string itself.
std::string ListSpec(const py::object& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  std::string out;
  for (const py::handle item : value) out += (out.empty() ? "" : ",") + py::str(item).cast<std::string>();
  return out;
}

// A trace argument: a path, or a dict of equal-length 1-D arrays by column name ("t", the
// rig's input and channels; NaN = not sampled), written to a CSV the trace reader reads
// with every check it makes of a file.
std::string TracePath(const py::handle& trace, const std::string& verb) {
  if (!py::isinstance<py::dict>(trace)) return py::str(py::module_::import("os").attr("fspath")(trace));
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  for (const auto& [key, column] : trace.cast<py::dict>()) {
    names.push_back(py::str(key).cast<std::string>());
    columns.push_back(ToVector(column, "trace column '" + names.back() + "'"));
    if (columns.back().size() != columns.front().size())
      throw InputError("trace column '" + names.back() + "' has " + std::to_string(columns.back().size()) +
                       " rows, '" + names.front() + "' " + std::to_string(columns.front().size()));
  }
  return Scratch().Write("trace", ".csv", FormatCsv(names, columns, {"trace given to maglev." + verb + " as arrays"}));
}

// ---------------------------------------------------------------------------------------
// The verbs.

// "a,b" from ["a", "b"] or the string; None: "".
std::string OptionalListSpec(const py::object& value) { return value.is_none() ? "" : ListSpec(value); }

py::dict Columns(const std::vector<std::string>& names, std::vector<std::vector<double>>&& columns) {
  py::dict out;
  for (size_t c = 0; c < names.size(); ++c) out[py::str(names[c])] = ToArray(std::move(columns[c]));
  return out;
}

py::dict Simulate(const py::object& model_arg, std::optional<double> V_rms, std::optional<double> duration,
                  std::optional<double> rate, double rtol, double atol, const std::optional<std::string>& method,
                  const py::object& supply_trace_arg, const py::object& noise, uint64_t seed, double z_rate,
                  const py::object& channels, double gap_offset, int samples_per_period, bool uncontrolled) {
  const std::string path = ModelPath(model_arg);
  const std::string supply_trace = supply_trace_arg.is_none() ? "" : TracePath(supply_trace_arg, "simulate");
  // The synthetic measurement of `maglev simulate --noise --seed --z-rate --channels`
  // (identify/measurement_noise.h); checked before the run.
  identify::MeasurementOptions measurement;
  const std::string noise_spec = ChannelSpec(noise);
  if (!noise_spec.empty()) measurement.noise = identify::ParseChannelValues(noise_spec, "--noise");
  measurement.seed = seed;
  if (!(z_rate >= 0.0)) throw InputError("--z-rate: expected a rate >= 0 Hz, got " + Exact(z_rate));
  measurement.z_rate = z_rate;
  measurement.channels = identify::SplitList(OptionalListSpec(channels));
  const bool measured = !noise_spec.empty() || !measurement.channels.empty() || z_rate > 0.0;
  if (ReadModelSystem(path) == "tuned_lc") {
    if (V_rms || !supply_trace.empty())
      throw InputError(path + ": --V-rms and --supply-trace apply to thomson_ring models only");
    const TunedLcModel model = LoadTunedLcModel(path);
    TunedLcSimOptions sim;
    sim.duration = duration.value_or(0.4);
    sim.initial_gap_offset = gap_offset;
    sim.samples_per_period = samples_per_period;
    if (const std::string why = sim.Validate(); !why.empty()) throw InputError("simulate: " + why);
    std::optional<TunedLcGains> gains;
    if (!uncontrolled) gains = model.gains;
    TunedLcTrace t = RunReleased([nominal = model.nominal, gains, sim](const Stopped&) {
      return SimulateTunedLc(nominal, gains, sim);
    });
    if (measured) {
      identify::MeasuredColumns m = identify::Measure(t, measurement);
      return Columns(m.names, std::move(m.columns));
    }
    return Columns({"t", "e", "i", "x"}, {std::move(t.t), std::move(t.e), std::move(t.i), std::move(t.x)});
  }
  RingModel model = LoadRingModel(path);
  if (V_rms) model.supply.V_rms = *V_rms;
  if (!supply_trace.empty()) {
    if (V_rms) throw InputError("--V-rms and --supply-trace exclude each other");
    model.supply.measured = ReadInputWaveform(supply_trace, "v");
  }
  RingSimulationOptions sim;
  sim.duration = duration.value_or(2.5);
  sim.rate = rate.value_or(5000.0);
  sim.ode.rtol = rtol;
  sim.ode.atol = {atol};
  // The CLI's default: dop853, or adams with a measured supply (docs/ring_simulation.md).
  const std::string m = method ? *method : supply_trace.empty() ? "dop853" : "adams";
  if (m != "dop853" && m != "adams" && m != "bdf")
    throw InputError("simulate: method: expected dop853, adams or bdf, got '" + m + "'");
  sim.integrator = m == "dop853" ? RingIntegrator::kDop853 : RingIntegrator::kCvodes;
  sim.ode.method = m == "bdf" ? OdeMethod::kBdf : OdeMethod::kAdams;
  if (const std::string why = sim.Validate(); !why.empty()) throw InputError("simulate: " + why);
  RingSimulationResult r = RunReleased([model, sim](const Stopped& stopped) {
    Progress progress("simulate", false);
    progress.SetInterruptCheck(stopped);
    return SimulateRing(model, sim, &progress);
  });
  if (measured) {
    identify::MeasuredColumns mc = identify::Measure(r.trace, measurement);
    return Columns(mc.names, std::move(mc.columns));
  }
  RingTrace& t = r.trace;
  return Columns({"t", "v", "i1", "i2", "z", "zdot"}, {std::move(t.t), std::move(t.v), std::move(t.i1),
                                                       std::move(t.i2), std::move(t.z), std::move(t.zdot)});
}

// The CLI's command lines, recorded in the results so that to_json() is the CLI's file
// (tests/python: byte for byte). They follow cli/cmd_equilibrium.cc (CommandLine),
// cli/cmd_roots.cc and cli/cmd_design.cc (DesignCommandLine), whose functions the library
// does not hold.
std::string EquilibriumCommand(const std::string& model, const std::optional<std::vector<double>>& V_rms) {
  std::string c = "maglev equilibrium --model " + model;
  if (V_rms) {
    c += " --V-rms";
    for (double v : *V_rms) c += " " + Exact(v);
  }
  return c + " --json -";  // the JSON the CLI prints: to_json()
}

Result Equilibrium(const py::object& model_arg, const py::object& V_rms_arg) {
  const std::string path = ModelPath(model_arg);
  std::optional<std::vector<double>> V_rms;  // a number or a list of them
  if (py::isinstance<py::float_>(V_rms_arg) || py::isinstance<py::int_>(V_rms_arg)) V_rms = {{V_rms_arg.cast<double>()}};
  else if (!V_rms_arg.is_none()) V_rms = ToVector(V_rms_arg, "V_rms");
  if (ReadModelSystem(path) == "tuned_lc") {
    if (V_rms) throw InputError("--V-rms and --waveform apply to thomson_ring models only");
    const TunedLcModel model = LoadTunedLcModel(path);
    TunedLcStaticResult r{EquilibriumCommand(path, V_rms), path, {path}, ComputeTunedLcStatic(model.nominal)};
    return Result("equilibrium", ToJsonText(r), Summary(r, model.nominal.restoring == TunedLcRestoring::kSpring));
  }
  const RingModel model = LoadRingModel(path);
  const std::vector<double> voltages = V_rms ? *V_rms : std::vector<double>{model.supply.V_rms};
  RingEquilibriumResult r{"", path, {path}, {}};
  r.equilibria = RunReleased([model, voltages](const Stopped& stopped) {
    std::vector<RingEquilibrium> out;
    for (double v : voltages) {
      if (stopped()) throw Interrupted("equilibrium: interrupted");
      out.push_back(SolveRingEquilibrium(model, v));
    }
    return out;
  });
  r.command = EquilibriumCommand(path, V_rms);
  std::string summary;
  for (const RingEquilibrium& eq : r.equilibria) summary += Summary(eq);
  return Result("equilibrium", ToJsonText(r), summary);
}

py::dict Inductance(const std::string& geometry_path, const py::object& z_arg, double rel_tol) {
  const std::vector<double> z =
      py::isinstance<py::str>(z_arg)
          ? ParseZGrid(z_arg.cast<std::string>())
          : ToVector(z_arg, "z");
  const CoilRingGeometry geometry = LoadGeometry(geometry_path);
  GeometryCurveOptions options;
  options.rel_tol = rel_tol;
  options.progress = false;
  GeometryCurve c = RunReleased([geometry, z, options](const Stopped&) { return ComputeGeometryCurve(geometry, z, options); });
  py::dict out;
  out["z"] = ToArray(std::move(c.z));
  out["M"] = ToArray(std::move(c.M));
  out["dM_dz"] = ToArray(std::move(c.dM_dz));
  out["M_air"] = ToArray(std::move(c.M_air));
  out["M_core"] = ToArray(std::move(c.M_core));
  if (c.lossy_core) out["M_core_imag"] = ToArray(std::move(c.M_core_imag));
  out["max_rel_error"] = c.max_rel_error;
  return out;
}

identify::CurveFitOptions FitOptions(std::optional<double> sigma, double level, std::optional<std::string> noise) {
  identify::CurveFitOptions o;
  o.sigma = sigma;
  o.level = level;
  if (noise) {
    if (*noise == "relative") o.noise_model = identify::NoiseModel::kRelative;
    else if (*noise == "absolute") o.noise_model = identify::NoiseModel::kAbsolute;
    else throw InputError("noise: expected relative or absolute, got '" + *noise + "'");
  }
  return o;
}

Result FitCurve(const std::string& kind, identify::CurveData data, const identify::CurveFitOptions& options,
                double x_e) {
  if (data.x.size() != data.y.size())
    throw InputError(kind + ": " + std::to_string(data.x.size()) + " x values but " + std::to_string(data.y.size()) + " y values");
  data.source = "arrays given to maglev." + kind;
  FitReport r = RunReleased([kind, data, options, x_e](const Stopped&) {
    if (kind == "fit_exponential") return identify::FitExponentialMz(data, options);
    if (kind == "fit_semi_empirical") return identify::FitSemiEmpirical(data, options);
    return identify::FitInductanceGap(data, x_e, options);
  });
  r.command = "python: maglev." + kind + "(...)";
  return Result(kind, ToJsonText(r), r.Summary());
}

// One option of the trace inputs (identify, validate) given as a keyword: false if `key` is
// not one of them.
bool SetTraceInput(identify::TraceInputs& in, const std::string& key, const py::object& v) {
  if (key == "noise") in.noise = ChannelSpec(v);
  else if (key == "sensors") in.sensors = ChannelSpec(v);
  else if (key == "rtol") in.rtol = v.cast<double>();
  else if (key == "delimiter") in.delimiter = v.cast<std::string>();
  else if (key == "columns") in.columns = v.cast<std::string>();
  else if (key == "decimal_comma") in.decimal_comma = v.cast<bool>();
  else if (key == "no_header") in.no_header = v.cast<bool>();
  else if (key == "sample_time") in.sample_time = v.cast<double>();
  else if (key == "encoding") in.encoding = v.cast<std::string>();
  else if (key == "thousands_separator") in.thousands = v.cast<std::string>();
  else if (key == "bridge_gaps") in.bridge_gaps = v.cast<bool>();
  else if (key == "force") in.force = v.cast<bool>();
  else if (key == "switch_on")
    in.switch_on = py::isinstance<py::str>(v) || py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)
                       ? std::vector<std::string>{py::str(v).cast<std::string>()}
                       : v.cast<std::vector<std::string>>();
  else if (key == "rig_options")
    for (const auto& [name, values] : v.cast<py::dict>())
      in.rig_options[py::str(name).cast<std::string>()] =
          py::isinstance<py::float_>(values) || py::isinstance<py::int_>(values)
              ? std::vector<double>{values.cast<double>()}
              : values.cast<std::vector<double>>();
  else return false;
  return true;
}

// Traces: one (a path or a dict of arrays) or a list of them.
std::vector<std::string> TracePaths(const py::object& traces, const std::string& verb) {
  std::vector<std::string> out;
  if (py::isinstance<py::dict>(traces) || py::isinstance<py::str>(traces)) out.push_back(TracePath(traces, verb));
  else
    for (const py::handle t : traces) out.push_back(TracePath(t, verb));
  return out;
}

IdentifyResult Identify(const py::object& model_arg, const py::object& traces_arg, const py::object& free,
                        const py::kwargs& kw) {
  identify::IdentifyRequest r;
  r.in.model = ModelPath(model_arg);
  r.in.traces = TracePaths(traces_arg, "identify");
  r.free = ListSpec(free);
  for (const auto& [key_handle, value] : kw) {
    const std::string key = py::str(key_handle);
    const py::object v = py::reinterpret_borrow<py::object>(value);
    if (SetTraceInput(r.in, key, v)) continue;
    if (key == "bounds") r.bounds = BoundsSpec(v);
    else if (key == "loss") r.loss = v.cast<std::string>();
    else if (key == "loss_scale") r.loss_scale = v.cast<double>();
    else if (key == "starts") r.starts = v.cast<int>();
    else if (key == "seed") r.seed = v.cast<uint64_t>();
    else if (key == "threads") r.threads = v.cast<int>();
    else if (key == "max_iterations") r.max_iterations = v.cast<int>();
    else if (key == "profile") r.profile = ListSpec(v);
    else if (key == "profile_points") r.profile_points = v.cast<int>();
    else if (key == "profile_steps") r.profile_steps = v.cast<int>();
    else if (key == "initial_state") r.initial_state = v.cast<std::string>();
    else if (key == "validate_on") r.validate_on = TracePaths(v, "identify");
    else throw InputError("identify: unknown option '" + key + "' (docs/python.md lists them)");
  }
  // The CLI's checks of its validated options (CLI::Range / IsMember there).
  if (r.loss != "none" && r.loss != "huber" && r.loss != "cauchy")
    throw InputError("--loss: expected none, huber or cauchy, got '" + r.loss + "'");
  if (r.starts < 1 || r.threads < 1 || r.max_iterations < 1 || r.profile_points < 1 || r.profile_steps < 1)
    throw InputError("identify: starts, threads, max_iterations, profile_points and profile_steps must be >= 1");
  const std::shared_ptr<identify::IdentifyOutcome> outcome = RunReleased([r](const Stopped& stopped) {
    Progress progress("identify", false);
    progress.SetInterruptCheck(stopped);
    return std::make_shared<identify::IdentifyOutcome>(identify::RunIdentify(r, {}, &progress));
  });
  return IdentifyResult(*outcome, r.in.traces);
}

ValidateResult Validate(const py::object& model_arg, const py::object& traces_arg, const py::kwargs& kw) {
  identify::TraceInputs in;
  in.model = ModelPath(model_arg);
  in.traces = TracePaths(traces_arg, "validate");
  for (const auto& [key_handle, value] : kw) {
    const std::string key = py::str(key_handle);
    if (!SetTraceInput(in, key, py::reinterpret_borrow<py::object>(value)))
      throw InputError("validate: unknown option '" + key + "' (docs/python.md lists them)");
  }
  const std::shared_ptr<identify::ValidateOutcome> outcome = RunReleased([in](const Stopped&) {
    return std::make_shared<identify::ValidateOutcome>(identify::RunValidate(in, {}));
  });
  return ValidateResult(outcome->result, in.traces);
}

Result Roots(const py::object& model_arg, std::optional<double> Kp, std::optional<double> T, std::optional<int> n,
             std::optional<int> sign, bool uncontrolled) {
  const std::string path = ModelPath(model_arg);
  const TunedLcModel model = LoadTunedLcModel(path);
  RootsResult r;
  if (!uncontrolled) {
    r.gains = model.gains;
    if (Kp) r.gains->Kp = *Kp;
    if (T) r.gains->T = *T;
    if (n) r.gains->n = *n;
    if (sign) r.gains->sign = *sign;
  }
  r.modes = RunReleased([nominal = model.nominal, gains = r.gains](const Stopped&) { return AnalyseModes(nominal, gains); });
  bool finite = !r.modes.roots.empty() && std::isfinite(r.modes.spectral_abscissa);
  for (const std::complex<double>& root : r.modes.roots) finite = finite && std::isfinite(root.real()) && std::isfinite(root.imag());
  if (!finite)
    throw SolverError("the roots of the characteristic polynomial of " + path +
                      " are not finite with these gains (its coefficients overflow)");
  // cli/cmd_roots.cc: the gains used, so that it can be retyped.
  std::ostringstream command;
  command << "maglev roots --model " << path;
  if (uncontrolled) command << " --uncontrolled";
  if (r.gains)
    command << " --Kp " << Exact(r.gains->Kp) << " --T " << Exact(r.gains->T) << " --n " << r.gains->n
            << " --sign " << r.gains->sign;
  command << " --json";
  r.command = command.str();
  r.model = path;
  r.inputs = {path};
  return Result("roots", ToJsonText(r), Summary(r));
}

// cli/cmd_design.cc DesignCommandLine: the bounds as used; " --json J" only if `json` is given.
std::string DesignCommand(const std::string& model, const design::GainDesignOptions& opt, uint64_t seed, bool verify,
                          const std::string& robust_from, int robust_samples, const std::string& json) {
  const TunedLcDesignBounds& b = opt.bounds;
  std::ostringstream os;
  os << "maglev design --model " << model << " --Kp " << Exact(b.Kp_min) << ":" << Exact(b.Kp_max) << " --T "
     << Exact(b.T_min) << ":" << Exact(b.T_max) << " --n " << b.n_min << ":" << b.n_max << " --min-damping "
     << Exact(b.min_damping);
  if (b.max_gain) os << " --max-gain " << Exact(*b.max_gain);
  os << " --sign " << (opt.signs.size() > 1 ? std::string("both") : std::to_string(opt.signs.front()));
  os << " --seed " << seed;
  if (verify) os << " --verify";
  if (!robust_from.empty()) os << " --robust-from " << robust_from << " --robust-samples " << robust_samples;
  if (!json.empty()) os << " --json " << json;
  return os.str();
}

Result Design(const py::object& model_arg, std::optional<std::pair<double, double>> Kp,
              std::optional<std::pair<double, double>> T, std::optional<std::pair<int, int>> n,
              std::optional<double> min_damping, std::optional<double> max_gain, const py::object& sign,
              uint64_t seed, bool verify, const py::object& robust_from_arg, int robust_samples,
              const py::object& json_arg) {
  const std::string path = ModelPath(model_arg);
  const std::string robust_from = robust_from_arg.is_none() ? "" : py::str(py::module_::import("os").attr("fspath")(robust_from_arg)).cast<std::string>();
  const std::string json = json_arg.is_none() ? "" : py::str(py::module_::import("os").attr("fspath")(json_arg)).cast<std::string>();
  if (robust_samples < 1 || robust_samples > 1000)
    throw InputError("--robust-samples: Value " + std::to_string(robust_samples) + " not in range [1 - 1000]");
  const TunedLcModel model = LoadTunedLcModel(path);
  design::GainDesignOptions opt;
  opt.bounds = model.design;
  opt.seed = seed;
  if (Kp) std::tie(opt.bounds.Kp_min, opt.bounds.Kp_max) = *Kp;
  if (T) std::tie(opt.bounds.T_min, opt.bounds.T_max) = *T;
  if (n) std::tie(opt.bounds.n_min, opt.bounds.n_max) = *n;
  if (min_damping) opt.bounds.min_damping = *min_damping;
  if (max_gain) opt.bounds.max_gain = *max_gain;
  // As the CLI: no sign, both conventions (the summary says which is the model file's).
  if (sign.is_none() || (py::isinstance<py::str>(sign) && sign.cast<std::string>() == "both")) opt.signs = {-1, 1};
  else opt.signs = {sign.cast<int>()};
  if (const std::string why = opt.Validate(); !why.empty()) throw InputError("design: " + why);
  DesignResult r;
  r.command = DesignCommand(path, opt, seed, verify, robust_from, robust_samples, json);
  r.model = path;
  r.inputs = {path};
  r.seed = seed;
  std::vector<TunedLcParameters> sets = {model.nominal};
  for (const auto& s : model.robust_sets) sets.push_back(s.parameters);
  if (!robust_from.empty()) {  // maglev design --robust-from: the same draws (design/identified_sets.h)
    design::IdentifiedSets drawn = design::DrawIdentifiedSets(robust_from, model.nominal, robust_samples, seed);
    sets.insert(sets.end(), drawn.sets.begin(), drawn.sets.end());
    r.inputs.push_back(robust_from);
    r.robust_from = std::move(drawn.record);
  }
  r.search = RunReleased([sets, opt](const Stopped& stopped) {
    Progress progress("design", false);
    progress.SetInterruptCheck(stopped);
    return design::DesignGains(sets, opt, &progress);
  });
  const SignDesign& best = r.search.by_sign[r.search.best];
  if (verify && r.search.feasible())
    r.verify = RunReleased([nominal = model.nominal, gains = best.gains](const Stopped&) {
      return design::VerifyGains(nominal, gains, TunedLcSimOptions{});
    });
  design::JudgeTunedLcDesign(model, opt, &r);  // the CLI's rows and failure (cli/cmd_design.cc)
  const std::string text = ToJsonText(r);
  if (!json.empty()) WriteFileAtomically(json, text);  // like the CLI, also for a failed design
  if (!r.failure.empty()) throw SolverError(r.failure);
  return Result("design", text, Summary(r));
}

std::string Report(const py::list& results, const std::string& out, const std::vector<std::string>& models,
                   const std::optional<std::string>& title) {
  reports::ReportOptions o;
  for (const py::handle item : results) {
    if (py::isinstance<Result>(item)) {
      const Result& r = item.cast<const Result&>();
      o.results.push_back(Scratch().Write(r.kind(), ".json", r.ToJson()));
    } else {
      o.results.push_back(py::str(py::module_::import("os").attr("fspath")(item)));
    }
  }
  o.models = models;
  o.out = out;
  if (title) o.title = *title;
  o.progress = false;
  if (const std::string why = o.Validate(); !why.empty()) throw InputError("report: " + why);
  RunReleased([o](const Stopped& stopped) mutable {
    o.interrupted = stopped;  // stops at the next section: no file written
    return reports::WriteReport(o);
  });
  return out;
}

}  // namespace
}  // namespace maglev::python

PYBIND11_MODULE(maglev, m) {
  using namespace maglev::python;
  namespace mg = maglev;
  m.doc() = "maglev: identify magnetic-levitation rigs from lab data and design their controllers (docs/python.md)";
  m.attr("__version__") = MAGLEV_VERSION;
  mg::identify::QuietSolverLog();
  py::module_::import("atexit").attr("register")(py::cpp_function(&JoinAbandoned));  // interrupted calls' workers  // Ceres' glog lines would duplicate what the results say

  // Error > InputError (bad input, the CLI's exit 2), JobFailed (a failed job, exit 1).
  py::handle error = PyErr_NewException("maglev.Error", PyExc_Exception, nullptr);
  m.attr("Error") = error;
  py::register_exception<mg::InputError>(m, "InputError", error);
  py::register_exception<mg::SolverError>(m, "JobFailed", error);

  py::class_<Model>(m, "Model", "A model file of any rig; its fit parameters by the papers' symbols, editable.")
      .def(py::init<std::string>(), py::arg("path"))
      .def_static("from_toml", &Model::FromToml, py::arg("text"), "A model from the text of a model file")
      .def_property_readonly("system", &Model::System)
      .def_property_readonly("file", &Model::File)
      .def_property_readonly("parameters", &Model::Parameters, "{symbol: value} in SI units")
      .def_property_readonly("units", &Model::Units, "{symbol: SI unit}")
      .def("__getitem__", &Model::Get)
      .def("__setitem__", &Model::Set)
      .def("to_toml", &Model::ToToml, "The model file text (with the edits)")
      .def("save", &Model::Save, py::arg("path"));

  py::class_<Result, std::shared_ptr<Result>>(m, "Result", "A result: the fields of the CLI's JSON file as attributes")
      .def_property_readonly("kind", &Result::kind)
      .def("to_json", &Result::ToJson, "The JSON text the CLI writes (the same writer)")
      .def("summary", &Result::SummaryText, "The CLI's printed summary")
      .def("fields", &Result::Fields, "The JSON fields as a dict")
      .def("save", &Result::Save, py::arg("path"), "Writes to_json() atomically")
      .def("__getattr__", &Result::Attribute)
      .def("__repr__", [](const Result& r) { return "<maglev.Result " + r.kind() + ">"; });
  py::class_<IdentifyResult, Result, std::shared_ptr<IdentifyResult>>(m, "IdentifyResult")
      .def_property_readonly("fitted_model", &IdentifyResult::FittedModel, "The fitted model file text (--out-model)")
      .def_property_readonly("fitted_traces", &IdentifyResult::FittedTraces, "Per trace, {column: array} of the fitted model")
      .def_property_readonly("fitted_csv", &IdentifyResult::FittedCsv, "Per trace, the --fitted-traces CSV text")
      .def_property_readonly("validation", &IdentifyResult::Validation, "The validate_on result, or None");
  py::class_<ValidateResult, Result, std::shared_ptr<ValidateResult>>(m, "ValidateResult")
      .def_property_readonly("predicted_traces", &ValidateResult::PredictedTraces, "Per trace, {column: array} of the model")
      .def_property_readonly("predicted_csv", &ValidateResult::PredictedCsv, "Per trace, the --predicted CSV text");

  m.def("simulate", &Simulate, py::arg("model"), py::arg("V_rms") = py::none(), py::arg("duration") = py::none(),
        py::arg("rate") = py::none(), py::arg("rtol") = 1e-8, py::arg("atol") = 1e-10, py::arg("method") = py::none(),
        py::arg("supply_trace") = py::none(), py::arg("noise") = py::none(), py::arg("seed") = 1,
        py::arg("z_rate") = 0.0, py::arg("channels") = py::none(), py::arg("gap_offset") = 1e-6,
        py::arg("samples_per_period") = 40, py::arg("uncontrolled") = false,
        "A run of the model: {column: array} (ring t, v, i1, i2, z, zdot; tuned_lc t, e, i, x); with noise,\n"
        "z_rate or channels the synthetic measurement of `maglev simulate --noise` (NaN = not sampled)");
  m.def("equilibrium", &Equilibrium, py::arg("model"), py::arg("V_rms") = py::none(),
        "The ring's equilibria at these V_rms (default the model's) or the tuned_lc static state");
  m.def("inductance", &Inductance, py::arg("geometry"), py::arg("z"), py::arg("rel_tol") = 1e-9,
        "M(z) of a coil-ring geometry file at z (array, or a grid spec 'start:stop:step')");
  m.def("fit_exponential", [](const py::object& z, const py::object& M, std::optional<double> sigma,
                              double level, std::optional<std::string> noise) {
          return FitCurve("fit_exponential", {"", ToVector(z, "z"), ToVector(M, "M"), {}}, FitOptions(sigma, level, noise), 0.0);
        }, py::arg("z"), py::arg("M"), py::arg("sigma") = py::none(), py::arg("level") = 0.95, py::arg("noise") = py::none());
  m.def("fit_semi_empirical", [](const py::object& z, const py::object& V_rms, std::optional<double> sigma,
                                 double level, std::optional<std::string> noise) {
          return FitCurve("fit_semi_empirical", {"", ToVector(z, "z"), ToVector(V_rms, "V_rms"), {}}, FitOptions(sigma, level, noise), 0.0);
        }, py::arg("z"), py::arg("V_rms"), py::arg("sigma") = py::none(), py::arg("level") = 0.95, py::arg("noise") = py::none());
  m.def("fit_inductance_gap", [](const py::object& x, const py::object& L, double x_e,
                                 std::optional<double> sigma, double level, std::optional<std::string> noise) {
          return FitCurve("fit_inductance_gap", {"", ToVector(x, "x"), ToVector(L, "L"), {}}, FitOptions(sigma, level, noise), x_e);
        }, py::arg("x"), py::arg("L"), py::arg("x_e"), py::arg("sigma") = py::none(), py::arg("level") = 0.95,
        py::arg("noise") = py::none());
  m.def("identify", &Identify, py::arg("model"), py::arg("traces"), py::arg("free"),
        "maglev identify: the CLI's options as keywords (docs/python.md)");
  m.def("roots", &Roots, py::arg("model"), py::arg("Kp") = py::none(), py::arg("T") = py::none(),
        py::arg("n") = py::none(), py::arg("sign") = py::none(), py::arg("uncontrolled") = false);
  m.def("validate", &Validate, py::arg("model"), py::arg("traces"),
        "maglev validate: the model's prediction of held-out traces; the trace options as keywords");
  m.def("design", &Design, py::arg("model"), py::arg("Kp") = py::none(), py::arg("T") = py::none(),
        py::arg("n") = py::none(), py::arg("min_damping") = py::none(), py::arg("max_gain") = py::none(),
        py::arg("sign") = py::none(), py::arg("seed") = 1, py::arg("verify") = false,
        py::arg("robust_from") = py::none(), py::arg("robust_samples") = 16, py::arg("json") = py::none(),
        "maglev design: robust_from an identify results file (path or IdentifyResult.save()); json the file to write");
  m.def("report", &Report, py::arg("results"), py::arg("out"), py::arg("models") = std::vector<std::string>{},
        py::arg("title") = py::none(), "An HTML report of results (objects or JSON files); returns out");
}
