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
#include "design/verify.h"
#include "identify/curve_fits.h"
#include "identify/identify_request.h"
#include "identify/solver_log.h"
#include "inductance/geometry.h"
#include "inductance/geometry_curve.h"
#include "inductance/z_grid.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/model_system.h"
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
// Long calls: the GIL released; Ctrl-C checked from the engine's progress reports on the
// calling (main) thread, with the GIL taken back only for PyErr_CheckSignals.

template <class Job>
auto RunReleased(Progress* progress, Job&& job) -> decltype(job()) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> interrupted{false};
  if (progress)
    progress->SetInterruptCheck([&] {
      if (std::this_thread::get_id() == caller && !interrupted) {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          PyErr_Clear();
          interrupted = true;
        }
      }
      return interrupted.load();
    });
  auto raise_interrupt = [] {  // named, so that it is told from a bare KeyboardInterrupt after the call
    PyErr_SetString(PyExc_KeyboardInterrupt, "maglev: interrupted (Ctrl-C); the job was stopped");
    throw py::error_already_set();
  };
  try {
    py::gil_scoped_release release;
    auto result = job();
    if (!interrupted) return result;
  } catch (...) {
    if (!interrupted) throw;
  }
  raise_interrupt();
  throw std::logic_error("unreachable");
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
        fitted_model_(o.rig->FormatModel(o.result.fitted, {"fitted by " + o.result.report.command})) {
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
std::string TracePath(const py::handle& trace) {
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
  return Scratch().Write("trace", ".csv", FormatCsv(names, columns, {"trace given to maglev.identify as arrays"}));
}

// ---------------------------------------------------------------------------------------
// The verbs.

py::dict Simulate(const py::object& model_arg, std::optional<double> V_rms, std::optional<double> duration,
                  std::optional<double> rate, double rtol, double atol, const std::string& method,
                  double gap_offset, int samples_per_period, bool uncontrolled) {
  const std::string path = ModelPath(model_arg);
  py::dict out;
  if (ReadModelSystem(path) == "tuned_lc") {
    const TunedLcModel model = LoadTunedLcModel(path);
    TunedLcSimOptions sim;
    sim.duration = duration.value_or(0.4);
    sim.initial_gap_offset = gap_offset;
    sim.samples_per_period = samples_per_period;
    if (const std::string why = sim.Validate(); !why.empty()) throw InputError("simulate: " + why);
    std::optional<TunedLcGains> gains;
    if (!uncontrolled) gains = model.gains;
    TunedLcTrace t = RunReleased(nullptr, [&] { return SimulateTunedLc(model.nominal, gains, sim); });
    out["t"] = ToArray(std::move(t.t));
    out["e"] = ToArray(std::move(t.e));
    out["i"] = ToArray(std::move(t.i));
    out["x"] = ToArray(std::move(t.x));
    return out;
  }
  RingModel model = LoadRingModel(path);
  if (V_rms) model.supply.V_rms = *V_rms;
  RingSimulationOptions sim;
  sim.duration = duration.value_or(2.5);
  sim.rate = rate.value_or(5000.0);
  sim.ode.rtol = rtol;
  sim.ode.atol = {atol};
  if (method != "dop853" && method != "adams" && method != "bdf")
    throw InputError("simulate: method: expected dop853, adams or bdf, got '" + method + "'");
  sim.integrator = method == "dop853" ? RingIntegrator::kDop853 : RingIntegrator::kCvodes;
  sim.ode.method = method == "bdf" ? OdeMethod::kBdf : OdeMethod::kAdams;
  if (const std::string why = sim.Validate(); !why.empty()) throw InputError("simulate: " + why);
  Progress progress("simulate", false);
  RingSimulationResult r = RunReleased(&progress, [&] { return SimulateRing(model, sim, &progress); });
  out["t"] = ToArray(std::move(r.trace.t));
  out["v"] = ToArray(std::move(r.trace.v));
  out["i1"] = ToArray(std::move(r.trace.i1));
  out["i2"] = ToArray(std::move(r.trace.i2));
  out["z"] = ToArray(std::move(r.trace.z));
  out["zdot"] = ToArray(std::move(r.trace.zdot));
  return out;
}

// The command a Python result records: the call, as `maglev.<verb>(<model>, ...)`.
std::string PythonCommand(const std::string& verb, const std::string& model, const std::string& args = "") {
  return "python: maglev." + verb + "('" + model + "'" + (args.empty() ? "" : ", " + args) + ")";
}

Result Equilibrium(const py::object& model_arg, const py::object& V_rms_arg) {
  const std::string path = ModelPath(model_arg);
  std::optional<std::vector<double>> V_rms;  // a number or a list of them
  if (py::isinstance<py::float_>(V_rms_arg) || py::isinstance<py::int_>(V_rms_arg)) V_rms = {{V_rms_arg.cast<double>()}};
  else if (!V_rms_arg.is_none()) V_rms = ToVector(V_rms_arg, "V_rms");
  if (ReadModelSystem(path) == "tuned_lc") {
    if (V_rms) throw InputError("V_rms applies to thomson_ring models only");
    const TunedLcModel model = LoadTunedLcModel(path);
    TunedLcStaticResult r{PythonCommand("equilibrium", path), path, {path}, ComputeTunedLcStatic(model.nominal)};
    return Result("equilibrium", ToJsonText(r), Summary(r, model.nominal.restoring == TunedLcRestoring::kSpring));
  }
  const RingModel model = LoadRingModel(path);
  const std::vector<double> voltages = V_rms ? *V_rms : std::vector<double>{model.supply.V_rms};
  std::ostringstream args;
  args.precision(17);
  if (V_rms) {
    args << "V_rms=[";
    for (size_t k = 0; k < voltages.size(); ++k) args << (k ? ", " : "") << voltages[k];
    args << "]";
  }
  RingEquilibriumResult r{PythonCommand("equilibrium", path, args.str()), path, {path}, {}};
  std::string summary;
  for (double v : voltages) {
    r.equilibria.push_back(RunReleased(nullptr, [&] { return SolveRingEquilibrium(model, v); }));
    summary += Summary(r.equilibria.back());
  }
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
  GeometryCurve c = RunReleased(nullptr, [&] { return ComputeGeometryCurve(geometry, z, options); });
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
  FitReport r = RunReleased(nullptr, [&] {
    if (kind == "fit_exponential") return identify::FitExponentialMz(data, options);
    if (kind == "fit_semi_empirical") return identify::FitSemiEmpirical(data, options);
    return identify::FitInductanceGap(data, x_e, options);
  });
  r.command = "python: maglev." + kind + "(...)";
  return Result(kind, ToJsonText(r), r.Summary());
}

IdentifyResult Identify(const py::object& model_arg, const py::object& traces_arg, const py::object& free,
                        const py::kwargs& kw) {
  identify::IdentifyRequest r;
  r.in.model = ModelPath(model_arg);
  if (py::isinstance<py::dict>(traces_arg) || py::isinstance<py::str>(traces_arg)) r.in.traces.push_back(TracePath(traces_arg));
  else
    for (const py::handle t : traces_arg) r.in.traces.push_back(TracePath(t));
  r.free = ListSpec(free);
  for (const auto& [key_handle, value] : kw) {
    const std::string key = py::str(key_handle);
    const py::object v = py::reinterpret_borrow<py::object>(value);
    if (key == "noise") r.in.noise = ChannelSpec(v);
    else if (key == "sensors") r.in.sensors = ChannelSpec(v);
    else if (key == "rtol") r.in.rtol = v.cast<double>();
    else if (key == "bounds") r.bounds = BoundsSpec(v);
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
    else if (key == "validate_on")
      for (const py::handle t : (py::isinstance<py::str>(v) || py::isinstance<py::dict>(v)) ? py::list(py::make_tuple(v)) : py::list(v))
        r.validate_on.push_back(TracePath(t));
    else if (key == "delimiter") r.in.delimiter = v.cast<std::string>();
    else if (key == "columns") r.in.columns = v.cast<std::string>();
    else if (key == "decimal_comma") r.in.decimal_comma = v.cast<bool>();
    else if (key == "bridge_gaps") r.in.bridge_gaps = v.cast<bool>();
    else if (key == "force") r.in.force = v.cast<bool>();
    else if (key == "switch_on")
      r.in.switch_on = py::isinstance<py::str>(v) || py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)
                           ? std::vector<std::string>{py::str(v).cast<std::string>()}
                           : v.cast<std::vector<std::string>>();
    else if (key == "rig_options")
      for (const auto& [name, values] : v.cast<py::dict>())
        r.in.rig_options[py::str(name).cast<std::string>()] =
            py::isinstance<py::float_>(values) || py::isinstance<py::int_>(values)
                ? std::vector<double>{values.cast<double>()}
                : values.cast<std::vector<double>>();
    else throw InputError("identify: unknown option '" + key + "' (docs/python.md lists them)");
  }
  // The CLI's checks of its validated options (CLI::Range / IsMember there).
  if (r.loss != "none" && r.loss != "huber" && r.loss != "cauchy")
    throw InputError("--loss: expected none, huber or cauchy, got '" + r.loss + "'");
  if (r.starts < 1 || r.threads < 1 || r.max_iterations < 1 || r.profile_points < 1 || r.profile_steps < 1)
    throw InputError("identify: starts, threads, max_iterations, profile_points and profile_steps must be >= 1");
  Progress progress("identify", false);
  const identify::IdentifyOutcome outcome = RunReleased(&progress, [&] { return identify::RunIdentify(r, {}, &progress); });
  return IdentifyResult(outcome, r.in.traces);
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
  r.modes = AnalyseModes(model.nominal, r.gains);
  bool finite = !r.modes.roots.empty() && std::isfinite(r.modes.spectral_abscissa);
  for (const std::complex<double>& root : r.modes.roots) finite = finite && std::isfinite(root.real()) && std::isfinite(root.imag());
  if (!finite) throw SolverError("the roots of the characteristic polynomial of " + path + " are not finite");
  r.command = PythonCommand("roots", path, uncontrolled ? "uncontrolled=True" : "");
  r.model = path;
  r.inputs = {path};
  return Result("roots", ToJsonText(r), Summary(r));
}

Result Design(const py::object& model_arg, std::optional<std::pair<double, double>> Kp,
              std::optional<std::pair<double, double>> T, std::optional<std::pair<int, int>> n,
              std::optional<double> min_damping, std::optional<double> max_gain, const py::object& sign,
              uint64_t seed, bool verify) {
  const std::string path = ModelPath(model_arg);
  const TunedLcModel model = LoadTunedLcModel(path);
  design::GainDesignOptions opt;
  opt.bounds = model.design;
  opt.seed = seed;
  if (Kp) std::tie(opt.bounds.Kp_min, opt.bounds.Kp_max) = *Kp;
  if (T) std::tie(opt.bounds.T_min, opt.bounds.T_max) = *T;
  if (n) std::tie(opt.bounds.n_min, opt.bounds.n_max) = *n;
  if (min_damping) opt.bounds.min_damping = *min_damping;
  if (max_gain) opt.bounds.max_gain = *max_gain;
  if (sign.is_none()) opt.signs = {model.gains.sign};
  else if (py::isinstance<py::str>(sign) && sign.cast<std::string>() == "both") opt.signs = {-1, 1};
  else opt.signs = {sign.cast<int>()};
  if (const std::string why = opt.Validate(); !why.empty()) throw InputError("design: " + why);
  DesignResult r;
  r.command = PythonCommand("design", path);
  r.model = path;
  r.inputs = {path};
  r.seed = seed;
  std::vector<TunedLcParameters> sets = {model.nominal};
  for (const auto& s : model.robust_sets) sets.push_back(s.parameters);
  Progress progress("design", false);
  r.search = RunReleased(&progress, [&] { return design::DesignGains(sets, opt, &progress); });
  r.nominal_gains = model.gains;
  r.nominal_modes = AnalyseModes(model.nominal, model.gains);
  const SignDesign& best = r.search.by_sign[r.search.best];
  if (verify && r.search.feasible())
    r.verify = RunReleased(nullptr, [&] { return design::VerifyGains(model.nominal, best.gains, TunedLcSimOptions{}); });
  if (!r.search.feasible())
    throw SolverError("no gains within the bounds " +
                      std::string(best.spectral_abscissa < 0.0 ? "meet the minimum damping ratio" : "stabilise the model") +
                      " of " + path);
  if (r.verify && !r.verify->decays) throw SolverError("the nonlinear run with the designed gains does not decay");
  return Result("design", ToJsonText(r), Summary(r));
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
  RunReleased(nullptr, [&] { return reports::WriteReport(o); });
  return out;
}

}  // namespace
}  // namespace maglev::python

PYBIND11_MODULE(maglev, m) {
  using namespace maglev::python;
  namespace mg = maglev;
  m.doc() = "maglev: identify magnetic-levitation rigs from lab data and design their controllers (docs/python.md)";
  m.attr("__version__") = MAGLEV_VERSION;
  mg::identify::QuietSolverLog();  // Ceres' glog lines would duplicate what the results say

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

  m.def("simulate", &Simulate, py::arg("model"), py::arg("V_rms") = py::none(), py::arg("duration") = py::none(),
        py::arg("rate") = py::none(), py::arg("rtol") = 1e-8, py::arg("atol") = 1e-10, py::arg("method") = "dop853",
        py::arg("gap_offset") = 1e-6, py::arg("samples_per_period") = 40, py::arg("uncontrolled") = false,
        "A run of the model: {column: array} (ring t, v, i1, i2, z, zdot; tuned_lc t, e, i, x)");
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
  m.def("design", &Design, py::arg("model"), py::arg("Kp") = py::none(), py::arg("T") = py::none(),
        py::arg("n") = py::none(), py::arg("min_damping") = py::none(), py::arg("max_gain") = py::none(),
        py::arg("sign") = py::none(), py::arg("seed") = 1, py::arg("verify") = false);
  m.def("report", &Report, py::arg("results"), py::arg("out"), py::arg("models") = std::vector<std::string>{},
        py::arg("title") = py::none(), "An HTML report of results (objects or JSON files); returns out");
}
