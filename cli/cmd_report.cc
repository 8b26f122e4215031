// maglev report: one self-contained HTML report from results files; with --baseline, the
// regression verdict of every parameter and metric (exit 1 on a regression).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/output_paths.h"
#include "common/errors.h"
#include "reports/report.h"

namespace maglev::cli {
namespace {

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
  cmd->callback([o, baseline, tolerances, write_baseline] {
    reports::ReportOptions options = *o;
    if (!baseline->empty()) options.baseline = *baseline;
    if (!tolerances->empty()) options.tolerances = *tolerances;
    if (!write_baseline->empty()) options.write_baseline = *write_baseline;
    RunReport(options);
  });
}

}  // namespace maglev::cli
