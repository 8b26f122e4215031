// maglev fit: curve fits — eq 12 to an M(z) curve, eq 50 to equilibrium heights (with the
// eq 52 M(z) it implies), and L(x) of seed 003 eq 5 to gap/inductance data.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "common/command_line.h"
#include "cli/commands.h"
#include "cli/validators.h"
#include "cli/output_paths.h"
#include "common/errors.h"
#include "identify/curve_fits.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "results/results_json.h"
#include "ring/ring_model.h"

namespace maglev::cli {
namespace {

using identify::CurveData;

// The options every fit shares: the noise model and level, and the CSV dialect of its input.
struct CurveCliOptions {
  std::string noise_model;      // "relative" | "absolute"; "": the fit's default
  std::optional<double> sigma;  // given noise level; empty: estimated
  std::string delimiter = "auto";
  bool decimal_comma = false;

  identify::CurveFitOptions FitOptions() const {
    identify::CurveFitOptions f;
    if (noise_model == "relative") f.noise_model = identify::NoiseModel::kRelative;
    if (noise_model == "absolute") f.noise_model = identify::NoiseModel::kAbsolute;
    f.sigma = sigma;
    return f;
  }
  CsvDialect Dialect() const {
    const std::map<std::string, char> d = {{"auto", '\0'}, {"comma", ','}, {"semicolon", ';'}, {"tab", '\t'}};
    return {d.at(delimiter), decimal_comma};
  }
  // " --noise-model M --sigma S --delimiter D --decimal-comma", as given.
  std::string CommandLine() const {
    std::ostringstream os;
    if (!noise_model.empty()) os << " --noise-model " << noise_model;
    if (sigma) os << " --sigma " << Exact(*sigma);
    if (delimiter != "auto") os << " --delimiter " << delimiter;
    if (decimal_comma) os << " --decimal-comma";
    return os.str();
  }
};

void AddCurveOptions(CLI::App* cmd, CurveCliOptions* o, const std::string& y, const std::string& fit_default) {
  cmd->add_option("--noise-model", o->noise_model,
                  "noise the residuals assume: relative (sigma_k = sigma |" + y + "_k|, residual (" + y +
                      "_fit - " + y + ")/" + y + ")\nor absolute (sigma_k = sigma, residual " + y + "_fit - " + y +
                      "); default " + fit_default)
      ->check(CLI::IsMember({"relative", "absolute"}));
  cmd->add_option("--sigma", o->sigma,
                  "the noise level, a fraction of |" + y + "| (relative) or in the unit of " + y +
                      " (absolute, SI):\nstandard errors from it, chi2/nu with its p-value, normal-quantile "
                      "intervals;\nwithout it sigma is estimated from the residual variance and the 95 % "
                      "intervals use\nStudent's t with nu = N - P")
      ->check(CLI::Validator(
          [](std::string& v) {
            double x = 0.0;
            try {
              size_t used = 0;
              x = std::stod(v, &used);
              if (used != v.size()) return std::string("expected a number, got '" + v + "'");
            } catch (const std::exception&) {
              return std::string("expected a number, got '" + v + "'");
            }
            return std::isfinite(x) && x > 0.0 ? std::string() : "must be a finite number > 0, got " + v;
          },
          "SIGMA > 0", "positive"));
  cmd->add_option("--delimiter", o->delimiter,
                  "cell separator of the CSV (auto: the most frequent of , ; tab in the header)")
      ->check(CLI::IsMember({"auto", "comma", "semicolon", "tab"}))->capture_default_str();
  cmd->add_flag("--decimal-comma", o->decimal_comma,
                "numbers in the CSV are written 3,14 (headers may carry units: 'z [mm]', 'L (mH)')");
}

// The physically meaningful values of one curve column (SI unit `unit`).
struct ColumnRange {
  std::string name;
  double lo, hi;
  std::string unit;
};

// Columns `x`, `y` of a CSV; every row must give both, within their ranges; `increasing`: x
// strictly increasing (a sampled curve, not a scatter of points).
CurveData ReadCurve(const std::string& path, const ColumnRange& x, const ColumnRange& y,
                    const CsvDialect& dialect, bool increasing = false) {
  const CsvTable table = ReadCsv(path, dialect);
  const size_t xc = table.Require(x.name), yc = table.Require(y.name);
  if (increasing) table.RequireStrictlyIncreasing(xc);
  CurveData c;
  c.source = path;
  for (size_t r = 0; r < table.rows(); ++r) {
    for (auto [col, range] : {std::pair{xc, &x}, {yc, &y}}) {
      const std::string where = path + ":" + std::to_string(table.lines[r]) + ": column '" + table.names[col] + "'";
      if (!table.present[col][r]) throw InputError(where + " is empty");
      const double v = table.columns[col][r];
      if (!(v >= range->lo && v <= range->hi)) {
        std::ostringstream os;
        os << where << ": value " << v << " is outside [" << range->lo << ", " << range->hi << "] "
           << range->unit;
        throw InputError(os.str());
      }
    }
    c.x.push_back(table.columns[xc][r]);
    c.y.push_back(table.columns[yc][r]);
    c.lines.push_back(table.lines[r]);
  }
  return c;
}

void Finish(FitReport& report, const std::string& command, const std::vector<std::string>& inputs,
            const std::string& json) {
  report.command = command;
  report.inputs = inputs;
  if (const std::string bad = report.NonFinite(); !bad.empty())
    throw SolverError("the fit gave a non-finite " + bad + "; nothing written");
  std::cout << report.Summary();
  if (!json.empty()) {
    WriteFileAtomically(json, ToJsonText(report));
    std::cout << "results written to " << json << "\n";
  }
}

struct ExponentialOptions {
  std::string curve, json;
  CurveCliOptions fit;
};

struct SemiEmpiricalOptions {
  CurveCliOptions fit;
  std::string heights, model, json, curve_out, out_model;
  std::string z_grid = "0:0.3:0.001";
};

struct GapOptions {
  CurveCliOptions fit;
  std::string data, json;
  std::optional<double> x_e;
};

void RunExponential(const ExponentialOptions& o) {
  CheckOutputPaths({o.curve}, {{"--json", o.json}});
  FitReport r = identify::FitExponentialMz(ReadCurve(o.curve, {"z", -10.0, 10.0, "m"}, {"M", 0.0, 10.0, "H"}, o.fit.Dialect(), true), o.fit.FitOptions());
  Finish(r, "maglev fit exponential --curve " + o.curve + o.fit.CommandLine(), {o.curve}, o.json);
}

// START:STOP:STEP → the grid points, STOP included when it lies on the grid.
std::vector<double> ParseGrid(const std::string& spec) {
  double a = 0, b = 0, h = 0;
  char c1 = 0, c2 = 0;
  std::istringstream is(spec);
  if (!(is >> a >> c1 >> b >> c2 >> h) || c1 != ':' || c2 != ':' || !(h > 0.0) || !(b > a) ||
      !(a >= 0.0) || (b - a) / h > 1e7)
    throw InputError("--z: expected START:STOP:STEP with 0 <= START < STOP and STEP > 0, got '" + spec + "'");
  std::vector<double> z;
  for (long k = 0; a + static_cast<double>(k) * h <= b * (1.0 + 1e-12); ++k) z.push_back(a + static_cast<double>(k) * h);
  return z;
}

void RunSemiEmpirical(const SemiEmpiricalOptions& o) {
  CheckOutputPaths({o.heights, o.model},
                   {{"--json", o.json}, {"--curve-out", o.curve_out}, {"--out-model", o.out_model}});
  RingModel model = LoadRingModel(o.model);
  const std::vector<double> z_grid = ParseGrid(o.z_grid);
  FitReport r = identify::FitSemiEmpirical(ReadCurve(o.heights, {"z", 0.0, 10.0, "m"}, {"V_rms", 0.0, 1e5, "V"}, o.fit.Dialect()),
                                           o.fit.FitOptions());
  model.mutual_inductance = MzModel{};
  model.mutual_inductance.kind = MzKind::kSemiEmpirical;
  model.parameters[kMz0] = r.Parameter("gamma").value;
  model.parameters[kMz1] = r.Parameter("delta").value;
  model.parameters[kMz2] = model.parameters[kMz3] = 0.0;
  if (const std::string why = CheckRingModel(model); !why.empty())
    throw InputError(o.heights + ": the fitted eq 52 M(z) is not usable with " + o.model + ": " + why);
  std::vector<std::string> inputs = {o.heights, o.model};
  Finish(r, "maglev fit semi-empirical --heights " + o.heights + " --model " + o.model + o.fit.CommandLine(),
         inputs, o.json);
  std::cout << "\nmodel-file section (eq 52 with the circuit and mass of " << o.model << "):\n"
            << "[mutual_inductance]\nmodel = \"semi_empirical\"\ngamma = "
            << r.Parameter("gamma").value << "  # V/m\ndelta = " << r.Parameter("delta").value
            << "  # V\n";
  if (!o.curve_out.empty()) {
    std::vector<double> m, dm;
    for (double z : z_grid) {
      const MzValue<double> v = EvaluateMz(model.mutual_inductance, model.parameters, model.omega(), z);
      m.push_back(v.M);
      dm.push_back(v.dM);
    }
    WriteCsv(o.curve_out, {"z", "M", "dMdz"}, {z_grid, m, dm},
             {"eq 52 M(z) from maglev fit semi-empirical --heights " + o.heights + " --model " + o.model,
              "units: z m, M H, dMdz H/m"});
    std::cout << "M(z) curve written to " << o.curve_out << "\n";
  }
  if (!o.out_model.empty()) {
    WriteFileAtomically(o.out_model,
                        FormatRingModel(model, {"fitted by maglev fit semi-empirical --heights " +
                                                o.heights + " --model " + o.model}));
    std::cout << "model written to " << o.out_model << "\n";
  }
}

void RunGap(const GapOptions& o) {
  CheckOutputPaths({o.data}, {{"--json", o.json}});
  const CurveData data = ReadCurve(o.data, {"x", 0.0, 1.0, "m"}, {"L", 0.0, 1e3, "H"}, o.fit.Dialect());
  double x_e = 0.0;
  if (o.x_e) {
    x_e = *o.x_e;
  } else {
    const auto [lo, hi] = std::minmax_element(data.x.begin(), data.x.end());
    x_e = data.x.empty() ? 0.0 : 0.5 * (*lo + *hi);
  }
  FitReport r = identify::FitInductanceGap(data, x_e, o.fit.FitOptions());
  if (!o.x_e) r.notes.push_back("x_e defaults to the middle of the measured gaps");
  std::ostringstream cmd;
  cmd << "maglev fit inductance-gap --data " << o.data;
  if (o.x_e) cmd << " --x-e " << Exact(*o.x_e);
  cmd << o.fit.CommandLine();
  Finish(r, cmd.str(), {o.data}, o.json);
}

}  // namespace

void RegisterFit(CLI::App& app) {
  CLI::App* fit = app.add_subcommand(
      "fit",
      "Curve fits with Ceres: the exponential M(z) of eq 12, the semi-empirical V_rms = gamma z +\n"
      "delta of eq 50 (and its eq 52 M(z)), and L(x) = L_inf + k1/(x + k2) of the tuned-LC rig.\n"
      "Each starts from a guess derived from the data and reports standard errors and 95 %\n"
      "intervals: from the residual variance with Student's t (nu = N - P degrees of freedom), or\n"
      "from a given --sigma with the normal quantile and a chi2/nu test. --noise-model chooses\n"
      "relative or absolute residuals. Exit 1 if a fit does not converge, 2 for bad input.");
  fit->require_subcommand(1);

  auto e = std::make_shared<ExponentialOptions>();
  CLI::App* exp_cmd = fit->add_subcommand(
      "exponential", "Fit alpha1, alpha2, beta1, beta2 of eq 12 to an M(z) curve (CSV z,M in m, H;\n"
                     "measured or from `maglev inductance`), by default with relative residuals; reports the\n"
                     "maximum relative deviation over the curve");
  exp_cmd->add_option("--curve", e->curve, "CSV with columns z [m], M [H]")->required()->check(CLI::ExistingFile);
  exp_cmd->add_option("--json", e->json, "write the results JSON here (atomically)");
  AddCurveOptions(exp_cmd, &e->fit, "M", "relative");
  exp_cmd->callback([e] { RunExponential(*e); });

  auto s = std::make_shared<SemiEmpiricalOptions>();
  CLI::App* se = fit->add_subcommand(
      "semi-empirical",
      "Fit gamma, delta of V_rms = gamma z + delta (eq 50) to measured equilibrium heights by\n"
      "least squares on V, report the relative L2 error of section 5.2, and give the eq 52 M(z)\n"
      "as a model-file section, a curve (--curve-out) and a model file (--out-model)");
  se->add_option("--heights", s->heights, "CSV with columns V_rms [V], z [m]")->required()->check(CLI::ExistingFile);
  se->add_option("--model", s->model, "ring model file: R1, l1, R2, l2, m, g and f for eq 52")
      ->required()->check(CLI::ExistingFile);
  se->add_option("--json", s->json, "write the results JSON here (atomically)");
  se->add_option("--curve-out", s->curve_out, "write the eq 52 M(z) as CSV z,M,dMdz");
  se->add_option("--z", s->z_grid, "z grid of --curve-out, START:STOP:STEP in m")->capture_default_str();
  se->add_option("--out-model", s->out_model, "write the model file with the fitted eq 52 M(z)");
  AddCurveOptions(se, &s->fit, "V_rms", "absolute");
  se->callback([s] { RunSemiEmpirical(*s); });

  auto g = std::make_shared<GapOptions>();
  CLI::App* gap = fit->add_subcommand(
      "inductance-gap",
      "Fit L_inf, k1, k2 of L(x) = L_inf + k1/(x + k2) (seed 003, eq 5) to gap/inductance data\n"
      "and report L_e, K_x = dL/dx and K_2x = d2L/dx2 at x_e with standard errors");
  gap->add_option("--data", g->data, "CSV with columns x [m], L [H]")->required()->check(CLI::ExistingFile);
  gap->add_option("--x-e", g->x_e, "equilibrium gap x_e, m (default: the middle of the data)")
      ->check(Within(0.0, 1.0));
  gap->add_option("--json", g->json, "write the results JSON here (atomically)");
  AddCurveOptions(gap, &g->fit, "L", "absolute");
  gap->callback([g] { RunGap(*g); });
}

}  // namespace maglev::cli
