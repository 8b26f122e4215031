// Section "verification": the nonlinear time-domain run of the tuned-LC rig with the
// designed gains (and with the model file's gains), simulated here with the core library
// as `maglev design --verify` does, beside the decay the roots predict; and the ball
// levitator design's verification run as `maglev design --verify` recorded it.
#include <cmath>

#include "common/errors.h"
#include "reports/goal_table.h"
#include "reports/report_context.h"
#include "tuned_lc/simulation.h"

namespace maglev::reports {
namespace {

struct Run {
  std::string label;
  TunedLcGains gains;
  TunedLcTrace trace;
  MeasuredOscillation measured;
};

// The recorded verification of a ball design: every reference step (quantised run) beside its
// linear prediction, a row per goal (asked, predicted, measured), the margins read from the
// loop's frequency response measured with small sinusoids, and the error envelope's decay.
void BallVerificationTables(ReportContext& ctx, const ResultFile& r) {
  const BallDesignResult& d = r.doc.ball_design;
  ctx.html.Subheading(r.path);
  if (!d.verify) {
    ctx.html.Note(r.path + " has no verify block (run maglev design with --verify).");
    return;
  }
  const maglev::BallVerification& v = *d.verify;
  std::vector<Row> steps;
  for (const BallStepCheck& k : v.steps)
    steps.push_back({{FormatNumber(k.r_from, 4) + " → " + FormatNumber(k.r_to, 4)},
                     {FormatNumber(100.0 * k.predicted.overshoot, 4), "num"},
                     {FormatNumber(100.0 * k.overshoot, 4), "num"},
                     {FormatNumber(k.predicted.settling_time, 4), "num"},
                     {FormatNumber(k.settling_time, 4), "num"},
                     {FormatNumber(k.u_min, 4) + " – " + FormatNumber(k.u_max, 4), "num"},
                     {FormatNumber(k.peak_drive, 4), "num"},
                     k.within_limits ? Cell{"within limits", "pass"}
                                     : Cell{k.problem.empty() ? "SATURATES" : k.problem, "fail"}});
  ctx.html.Paragraph("Every reference step of the experiment, each from rest at the level before it, simulated for " +
                     FormatNumber(v.step.window, 4) + " s after it (SimulateBallLoop, ADC/DAC quantised), beside the "
                     "linear loop's prediction at the step's new level.");
  ctx.html.Table({"step [m]", "overshoot predicted [%]", "overshoot measured [%]", "settling predicted [s]",
                  "settling measured [s]", "u range [V]", "peak |K_a u|", "limits"},
                 steps);
  ctx.html.Table(GoalTableHeader(), GoalTableRows(v.checks));
  if (v.measured_margins.problem.empty())
    ctx.html.Paragraph("Margins measured: a 2 mV sinusoid added to the held output at each critical frequency of the "
                       "design (crossover, sensitivity peak, phase crossovers, noise peak) in the unquantised nonlinear "
                       "loop, L = −W_c/(W_c + D) from the Fourier coefficients over whole periods.");
  else
    ctx.html.Warning("The margins were not measured: " + v.measured_margins.problem);
  ctx.html.Paragraph(std::string("Verification ") + (v.passes ? "passes" : "FAILS") +
                     ": it passes only when every goal's row passes (the measured value where one was measured) and "
                     "every step stays within the drive's limits. The error envelope's decay per sample, " +
                     FormatNumber(v.measured_decay, 5) + " (" + std::to_string(v.fit_samples) +
                     " samples of the unquantised first step, prefilter off), is compared with the design's dominant "
                     "|z| at the step's new level, " + FormatNumber(v.predicted_decay, 5) + ".");
}

}  // namespace

void WriteVerificationSection(ReportContext& ctx) {
  ctx.html.BeginSection("verification", "Nonlinear verification");
  bool any = false;
  for (const ResultFile* r : ctx.OfKind(ResultKind::kDesign)) {
    const LcRig* rig = nullptr;
    for (const RecordedInput& in : r->inputs)
      if (!in.resolved.empty() && (rig = ctx.rigs.FindLc(in.resolved))) break;
    ctx.html.Subheading(r->path);
    if (!rig) {
      ctx.html.Note("The model file of " + r->path + " was not found; the nonlinear run needs it.");
      continue;
    }
    any = true;
    const DesignResult& d = r->doc.design;
    const std::optional<Verification>& recorded = d.verify;
    TunedLcSimOptions options;  // the defaults maglev design --verify uses
    if (recorded) options.duration = recorded->duration;
    const double skip = VerificationSkip(options.duration);
    const TunedLcParameters& p = rig->model.nominal;
    const SignDesign& best = d.search.by_sign.at(d.search.best);
    std::vector<Run> runs = {{"designed gains (sign " + std::to_string(best.sign) + ")", best.gains, {}, {}},
                             {"model file's gains", d.nominal_gains, {}, {}}};
    Plot plot;
    plot.title = "gap deviation x - x_e after a " + FormatNumber(options.initial_gap_offset) + " m offset";
    plot.xlabel = "t [s]";
    plot.ylabel = "x - x_e [m]";
    std::vector<Row> rows;
    try {
      for (Run& run : runs) {
        run.trace = SimulateTunedLc(p, run.gains, options);
        run.measured = MeasureOscillation(run.trace, p.x_e, skip);
        Series s{run.label, run.trace.t, {}, SeriesStyle::kLine};
        for (double x : run.trace.x) s.y.push_back(x - p.x_e);
        plot.series.push_back(s);
        rows.push_back({{run.label + " — recomputed now"}, {FormatNumber(run.measured.rate), "num"},
                        {FormatNumber(run.measured.omega / (2.0 * M_PI)), "num"},
                        {FormatNumber(run.measured.fit_rms, 3), "num"},
                        VerificationPasses(run.measured) ? Cell{"decays", "pass"} : Cell{"does not decay", "fail"}});
      }
    } catch (const SolverError& e) {
      ctx.html.Warning(std::string("The nonlinear simulation failed: ") + e.what());
      continue;
    }
    // The roots' prediction for the designed loop: an envelope ±A e^(sigma (t - t0)) through
    // the largest deviation in the first predicted period after the skipped start.
    const double sigma = recorded ? recorded->predicted_rate : NAN;
    const double fhz = recorded ? recorded->predicted_omega / (2.0 * M_PI) : NAN;
    if (std::isfinite(sigma) && fhz > 0.0) {
      const TunedLcTrace& t = runs.front().trace;
      double a0 = 0.0, t0 = skip;
      for (size_t k = 0; k < t.t.size(); ++k)
        if (t.t[k] >= skip && t.t[k] <= skip + 1.0 / fhz && std::fabs(t.x[k] - p.x_e) > a0) {
          a0 = std::fabs(t.x[k] - p.x_e);
          t0 = t.t[k];
        }
      Series up{"predicted envelope (roots)", {}, {}, SeriesStyle::kDashed};
      up.color = static_cast<int>(plot.series.size()) + 1;
      Series down = up;
      down.label = "";
      for (double time : t.t) {
        if (time < skip) continue;
        up.x.push_back(time);
        up.y.push_back(a0 * std::exp(sigma * (time - t0)));
      }
      down.x = up.x;
      for (double y : up.y) down.y.push_back(-y);
      plot.series.push_back(up);
      plot.series.push_back(down);
      rows.insert(rows.begin(), Row{{"designed gains — predicted by the roots"}, {FormatNumber(sigma), "num"},
                                    {FormatNumber(fhz), "num"}, {"—"}, {""}});
      rows.insert(rows.begin() + 1,
                  Row{{"designed gains — measured by maglev design --verify"},
                      {FormatNumber(recorded->measured.rate), "num"},
                      {FormatNumber(recorded->measured.omega / (2.0 * M_PI)), "num"},
                      {FormatNumber(recorded->measured.fit_rms, 3), "num"},
                      recorded->decays ? Cell{"decays", "pass"} : Cell{"does not decay", "fail"}});
    } else {
      ctx.html.Note(r->path + " has no verify block (run maglev design with --verify); the runs below "
                    "are computed by the report.");
    }
    ctx.AddFigure(plot, "Nonlinear simulation (SimulateTunedLc: full circuit at " + FormatNumber(p.f) +
                            " Hz, L(x), force ½ i² dL/dx, current feedback) of " + rig->file + " for " +
                            FormatNumber(options.duration) + " s, sampled once per supply period.");
    ctx.html.Table({"run", "decay rate Re s [1/s]", "frequency [Hz]", "Prony fit rms (rel.)", "verdict"}, rows);
    ctx.html.Paragraph("Decay rates and frequencies of the dominant oscillation, fitted (Prony) to the gap after "
                       "the first " + FormatNumber(skip) + " s.");
  }
  for (const ResultFile* r : ctx.OfKind(ResultKind::kBallDesign)) {
    any = true;
    BallVerificationTables(ctx, *r);
  }
  if (!any) ctx.html.Note("No design results with a readable tuned-LC model file, nor ball designs, were given.");
  ctx.html.EndSection();
}

}  // namespace maglev::reports
