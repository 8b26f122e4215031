// maglev report: one self-contained HTML report from results files; with --baseline, the
// regression verdict of every parameter and metric (exit 1 on a regression).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/validators.h"
#include "cli/output_paths.h"
#include "common/errors.h"
#include "reports/fleet_report.h"
#include "reports/report.h"

namespace maglev::cli {
namespace {

// --fleet: the fleet report of many rigs' results (reports/fleet_report.h); exit 1 on a drift.
void RunFleetReport(const reports::ReportOptions& o, double drift_sigma) {
  if (o.baseline || o.tolerances || o.write_baseline || !o.models.empty())
    throw InputError("--fleet: --baseline, --tolerances, --write-baseline and --model belong to the single-run report");
  CheckOutputPaths(o.results, {{"--out", o.out}});
  reports::FleetReportOptions f;
  f.results = o.results;
  f.out = o.out;
  f.drift_sigma = drift_sigma;
  f.progress = o.progress;
  if (o.title != "maglev report") f.title = o.title;
  const reports::FleetOutcome outcome = reports::WriteFleetReport(f);
  std::cout << "fleet report written to " << o.out << " (" << outcome.rigs << " rigs, " << outcome.results
            << " results, " << outcome.figures << " plots)\n";
  size_t drifted = 0;
  for (const reports::ParameterDrift& d : outcome.drifts)
    if (d.drifted) {
      ++drifted;
      std::cout << "DRIFT " << d.rig << " " << d.parameter << ": " << d.first << " (" << d.first_run << ") -> "
                << d.latest << " (" << d.latest_run << ") " << d.unit << ", " << d.sigmas << " sigma\n";
    }
  if (drifted) throw SolverError(std::to_string(drifted) + " parameter(s) drifted beyond " + std::to_string(drift_sigma) + " sigma");
}

void RunReport(const reports::ReportOptions& o) {
  std::vector<std::string> inputs = o.results;
  inputs.insert(inputs.end(), o.models.begin(), o.models.end());
  if (o.baseline) inputs.push_back(*o.baseline);
  if (o.tolerances) inputs.push_back(*o.tolerances);
  CheckOutputPaths(inputs, {{"--out", o.out}, {"--write-baseline", o.write_baseline.value_or("")}});
  const reports::ReportOutcome outcome = reports::WriteReport(o);
  std::cout << "report written to " << o.out << " (" << outcome.figures << " plots)\n";
  if (o.write_baseline) std::cout << "baseline written to " << *o.write_baseline << "\n";
  if (!outcome.compared) return;
  std::cout << "\n" << reports::FormatVerdictTable(outcome.verdicts) << "\n"
            << reports::VerdictSummary(outcome.verdicts) << "\n";
  if (outcome.regression())
    throw SolverError("regression against " + *o.baseline + ": " + reports::VerdictSummary(outcome.verdicts));
}

}  // namespace

void RegisterReport(CLI::App& app) {
  auto o = std::make_shared<reports::ReportOptions>();
  auto baseline = std::make_shared<std::string>();
  auto tolerances = std::make_shared<std::string>();
  auto write_baseline = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write one self-contained HTML report (inline SVG plots drawn by gnuplot) from results JSON\n"
      "files of equilibrium, roots, design, fit and identify: the rig and data files with hashes,\n"
      "parameters with standard errors and correlations, identifiability warnings, measured vs\n"
      "fitted traces with residuals, M(z), height vs V_rms, pole map, nonlinear verification.\n"
      "With --baseline, compare every parameter and metric (docs/reports.md); exit 1 on a regression.");
  cmd->add_option("--results", o->results, "results JSON files (one or more)")->required()->expected(1, -1);
  cmd->add_option("--out", o->out, "HTML file to write (atomically)")->required();
  cmd->add_option("--model", o->models, "model file(s) to describe beside those the results name")
      ->expected(1, -1)->check(CLI::ExistingFile);
  cmd->add_option("--title", o->title, "report title");
  cmd->add_option("--baseline", *baseline, "baseline JSON to compare against (regression mode)");
  cmd->add_option("--tolerances", *tolerances, "TOML file of tolerance rules overriding the defaults");
  cmd->add_option("--write-baseline", *write_baseline, "store the results' quantities as a baseline JSON");
  cmd->add_flag("!--no-progress", o->progress, "no progress line on stderr");
  auto fleet = std::make_shared<bool>(false);
  auto drift_sigma = std::make_shared<double>(3.0);
  cmd->add_flag("--fleet", *fleet,
                "a fleet report instead: --results are <rig>/<run>/<command>.json files (as `maglev batch\n"
                "plan` lays them out); one row per rig with its latest parameters, the drift of each from\n"
                "the rig's first run to its latest in sigma, drifted rigs first, and a trend figure per\n"
                "parameter; exit 1 when a rig drifted (docs/fleets.md)");
  cmd->add_option("--drift-sigma", *drift_sigma,
                  "with --fleet: a parameter drifted when |latest - first| > this x sqrt(sigma_first^2 + sigma_latest^2)")
      ->check(Within(1e-6, 1e6))->capture_default_str();
  cmd->callback([o, baseline, tolerances, write_baseline, fleet, drift_sigma] {
    reports::ReportOptions options = *o;
    if (!baseline->empty()) options.baseline = *baseline;
    if (!tolerances->empty()) options.tolerances = *tolerances;
    if (!write_baseline->empty()) options.write_baseline = *write_baseline;
    if (*fleet) RunFleetReport(options, *drift_sigma);
    else RunReport(options);
  });
}

}  // namespace maglev::cli
