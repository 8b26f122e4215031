// What every section of a report reads and writes: the results, the rigs, the document and
// its figures, and the progress line.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "reports/height_disagreement.h"
#include "reports/html.h"
#include "reports/plot.h"
#include "reports/regression.h"
#include "reports/result_file.h"
#include "reports/rig_models.h"

namespace maglev::reports {

class ReportContext {
 public:
  ReportContext(std::vector<ResultFile> results_in, RigSet rigs_in, std::string title, Progress* progress)
      : results(std::move(results_in)), rigs(std::move(rigs_in)), html(std::move(title)), progress_(progress) {}

  const std::vector<ResultFile> results;
  const RigSet rigs;
  HtmlDocument html;
  std::vector<Verdict> verdicts;  // filled in regression mode
  bool compared = false;

  // The results of one kind, in command-line order.
  std::vector<const ResultFile*> OfKind(ResultKind kind) const;
  std::vector<const ResultFile*> FitResults() const;

  // Renders `plot` with gnuplot into the document (skipped, with a note, if it has no data).
  void AddFigure(const Plot& plot, const std::string& caption);
  size_t figures() const { return figures_; }

  // The fitted ring models' equilibrium heights compared against their uncertainties
  // (height_disagreement.h): computed on the first call (the summary's), kept for the heights section.
  const std::vector<HeightComparison>& HeightComparisons();

  // Advances the progress line (one step per section).
  void Step(const std::string& what);
  void SetSteps(int steps) { steps_ = steps; }

 private:
  Progress* progress_;
  size_t figures_ = 0;
  std::optional<std::vector<HeightComparison>> height_comparisons_;
  int steps_ = 1, step_ = 0;
};

// Each writes one <section> with the id in its name; a section whose data the results lack
// says so in a note, so every report has the same outline.
void WriteSummarySection(ReportContext& ctx);       // id "summary": the first screen
void WriteRigSection(ReportContext& ctx);           // id "rig": rigs, results and data files
void WriteParametersSection(ReportContext& ctx);    // id "parameters"
void WriteProfilesSection(ReportContext& ctx);      // id "profiles": profile likelihoods
void WriteTracesSection(ReportContext& ctx);        // id "traces": measured vs fitted, residuals
void WriteGoodnessSection(ReportContext& ctx);      // id "goodness": per-channel tests, autocorrelation
void WriteMzSection(ReportContext& ctx);            // id "mz"
void WriteHeightsSection(ReportContext& ctx);       // id "heights": height vs V_rms
void WritePolesSection(ReportContext& ctx);         // id "poles"
void WriteVerificationSection(ReportContext& ctx);  // id "verification"
void WritePlanSection(ReportContext& ctx);          // id "plan": predicted precision of planned experiments
void WriteRegressionSection(ReportContext& ctx);    // id "regression" (regression mode only)

}  // namespace maglev::reports
