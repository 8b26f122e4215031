// Section "parameters": per fit, the parameter table (value, standard error, unit, fixed),
// derived quantities, the correlation matrix, the directions, fit statistics, termination and
// the identifiability warnings; the design's gains; the equilibrium and static-state tables.
#include <cmath>

#include "reports/goal_table.h"
#include "reports/report_context.h"

namespace maglev::reports {
namespace {

Cell NumCell(std::optional<double> v) { return {FormatNumber(v), "num"}; }

// Shade class of |rho|: c0 < 0.5 <= c1 < 0.8 <= c2 < 0.9 <= c3 < 0.95 <= c4 < 0.99 <= c5.
std::string Shade(double rho) {
  const double a = std::fabs(rho);
  const int k = a < 0.5 ? 0 : a < 0.8 ? 1 : a < 0.9 ? 2 : a < 0.95 ? 3 : a < 0.99 ? 4 : 5;
  return "c" + std::to_string(k);
}

void FitTables(ReportContext& ctx, const ResultFile& r) {
  const FitReport& f = r.doc.fit;
  const FitSections& sections = r.doc.fit_sections;
  ctx.html.Subheading(std::string(KindName(r.kind)) + ": " + r.path);
  if (sections.termination) {
    std::string line = "Termination: " + f.termination + " after " + FormatNumber(f.iterations) +
                       " iterations (" + f.message + ")";
    if (f.converged) ctx.html.Paragraph(line);
    else ctx.html.Warning(line + " — the fit did not converge");
  }
  std::vector<Row> rows;
  for (const FitParameter& p : f.parameters) {
    std::optional<double> rel;
    if (p.std_error && p.value != 0.0) rel = 100.0 * *p.std_error / std::fabs(p.value);
    Cell status_cell{p.fixed ? "fixed" : "free"};
    if (!p.fixed && !p.identifiable) status_cell = {"free, NOT identifiable", "warn"};
    // On a bound the standard error is no two-sided interval (the profile gives the one-sided one).
    if (!p.at_bound.empty()) {
      status_cell = {"free, on its " + p.at_bound + " bound: no two-sided interval", "warn"};
      rel.reset();
    }
    rows.push_back({{p.name}, NumCell(p.value), NumCell(p.at_bound.empty() ? p.std_error : std::nullopt), {FormatNumber(rel, 3), "num"},
                    {p.unit}, NumCell(p.start), status_cell});
  }
  ctx.html.Table({"parameter", "value", "std error", "std error %", "unit", "start", "status"}, rows);

  if (!f.derived.empty()) {
    rows.clear();
    for (const DerivedQuantity& q : f.derived)
      rows.push_back({{q.name}, NumCell(q.value), NumCell(q.std_error), {q.unit}});
    ctx.html.Paragraph("Derived quantities (standard errors by the delta method):");
    ctx.html.Table({"quantity", "value", "std error", "unit"}, rows);
  }

  if (!f.correlation_names.empty()) {
    std::vector<std::string> head = {"correlation"};
    for (const std::string& n : f.correlation_names) head.push_back(n);
    rows.clear();
    for (Eigen::Index a = 0; a < f.correlation.rows(); ++a) {
      Row row = {{head.at(static_cast<size_t>(a) + 1)}};
      for (Eigen::Index b = 0; b < f.correlation.cols(); ++b) {
        const double x = f.correlation(a, b);
        if (std::isfinite(x)) row.push_back({FormatNumber(x, 3), Shade(x)});
        else row.push_back({"n/a", "warn"});
      }
      rows.push_back(row);
    }
    ctx.html.Table(head, rows);
    if (f.correlation_names.size() >= 2) {
      Plot map;
      map.title = "parameter correlations";
      map.ylabel = "correlation";
      map.width = map.height = std::min(760, 300 + 40 * static_cast<int>(f.correlation_names.size()));
      HeatMap& h = map.heatmap.emplace();
      h.names = f.correlation_names;
      for (Eigen::Index a = 0; a < f.correlation.rows(); ++a) {
        std::vector<double>& row = h.values.emplace_back();
        for (Eigen::Index b = 0; b < f.correlation.cols(); ++b) row.push_back(f.correlation(a, b));
      }
      ctx.AddFigure(map, "Correlations of the free parameters' estimates (the table above as colours): look for "
                         "dark red or blue cells off the diagonal — two parameters the data move together "
                         "(|rho| near 1) are pinned down only as a combination (see the directions below).");
    }
  }

  if (f.directions && !f.directions->directions.empty()) {
    rows.clear();
    for (const FitDirection& d : f.directions->directions) {
      std::optional<double> rel, unit;
      if (d.combination_std_error) rel = 100.0 * *d.combination_std_error;
      if (d.std_error) unit = 100.0 * *d.std_error;
      rows.push_back({{d.combination}, {FormatNumber(rel, 3), "num"}, {FormatNumber(unit, 3), "num"},
                      d.poorly_determined ? Cell{"poorly determined", "warn"} : Cell{"determined", "pass"}});
    }
    ctx.html.Paragraph("Directions of the scaled Fisher information, weakest first (docs/identification.md): "
                       "the combination each names, its relative standard error, and that of the unit direction; "
                       "poorly determined above " + FormatNumber(100.0 * f.directions->threshold) + " %.");
    ctx.html.Table({"combination", "std error %", "unit direction std error %", "verdict"}, rows);
  }

  if (sections.statistics) {
    ctx.html.Paragraph("Cost " + FormatNumber(f.initial_cost) + " → " + FormatNumber(f.final_cost) + " over " +
                       FormatNumber(static_cast<double>(f.residuals)) + " residuals; residual variance " +
                       FormatNumber(f.residual_variance) + ".");
    if (!f.channels.empty()) {
      rows.clear();
      for (const ChannelStatistics& ch : f.channels) {
        std::string sigma = FormatNumber(ch.sigma);
        if (ch.sigma_estimated) sigma += " (estimated)";
        rows.push_back({{ch.source}, {ch.channel}, NumCell(static_cast<double>(ch.samples)),
                        {sigma + " " + ch.unit, "num"}, {FormatNumber(ch.rms_residual) + " " + ch.unit, "num"},
                        NumCell(ch.chi2_per_sample),
                        {std::isfinite(ch.relative_l2) ? FormatNumber(100.0 * ch.relative_l2, 4) + " %" : "—", "num"}});
      }
      ctx.html.Table({"source", "channel", "samples", "sigma", "rms residual", "chi2 / sample",
                      "relative L2"}, rows);
    }
  }

  if (!f.identifiability.empty()) {
    for (const IdentifiabilityWarning& w : f.identifiability)
      ctx.html.Warning("Identifiability (" + w.kind + "): " + w.message +
                       (w.remedy.empty() ? "" : " Remedy: " + w.remedy));
  } else if (sections.identifiability) {
    ctx.html.Paragraph("Identifiability: no warnings (every free parameter is determined by the data).");
  }
  for (const std::string& n : f.notes) ctx.html.Note(n);
}

// One row of the loop table: `abscissa` as recorded for the loop (a design's: the worst over
// the parameter sets), the dominant pair of `modes`; `feasible` for designed loops.
void GainsRow(std::vector<Row>& rows, const std::string& what, const TunedLcGains& g, double abscissa,
              const TunedLcModes& modes, std::optional<bool> feasible) {
  std::optional<double> frequency, damping;
  if (modes.dominant_pair) {
    frequency = modes.dominant_pair->imag() / (2.0 * M_PI);
    damping = -modes.dominant_pair->real() / std::abs(*modes.dominant_pair);
  }
  const bool stable = modes.spectral_abscissa < 0.0;
  rows.push_back({{what}, NumCell(g.Kp), NumCell(g.T), NumCell(g.n), NumCell(g.sign), NumCell(abscissa),
                  NumCell(frequency), NumCell(damping),
                  feasible ? Cell{*feasible ? "stabilising" : "NOT stabilising", *feasible ? "pass" : "fail"}
                           : Cell{stable ? "stable" : "UNSTABLE", stable ? "pass" : "fail"}});
}

void DesignTables(ReportContext& ctx, const ResultFile& r) {
  const DesignResult& d = r.doc.design;
  ctx.html.Subheading("design: " + r.path);
  std::vector<Row> rows;
  GainsRow(rows, "model file's gains", d.nominal_gains, d.nominal_modes.spectral_abscissa, d.nominal_modes,
           std::nullopt);
  for (const SignDesign& s : d.search.by_sign)
    GainsRow(rows, "designed, sign " + FormatNumber(s.sign), s.gains, s.spectral_abscissa, s.modes, s.feasible);
  ctx.html.Table({"loop", "K_p [V/A^2]", "T [s]", "n", "sign", "spectral abscissa [1/s]",
                  "dominant pair [Hz]", "damping ratio", "verdict"}, rows);
  std::string drawn;
  if (d.robust_from)
    drawn = ", " + FormatNumber(static_cast<double>(d.robust_from->sets.size())) +
            " of them drawn from the uncertainty reported in " + d.robust_from->results +
            " (maglev design --robust-from)";
  ctx.html.Paragraph("Designed over " + FormatNumber(static_cast<double>(d.search.parameter_sets)) +
                     " parameter set(s)" + drawn + "; the spectral abscissa of a designed loop is the worst over them.");
}

// The ball design's gains (model file's and designed) with their poles, and the constraints.
void BallDesignTables(ReportContext& ctx, const ResultFile& r) {
  const BallDesignResult& d = r.doc.ball_design;
  ctx.html.Subheading("ball design: " + r.path);
  const auto gains_row = [](const std::string& what, const BallGains& g, const BallPoleSummary& p, double worst,
                            std::optional<double> worst_damping) {
    const bool stable = worst < 1.0;
    return Row{{what}, NumCell(g.Kp), NumCell(g.Ki), NumCell(g.Kd), NumCell(g.Tf), NumCell(p.spectral_radius),
               NumCell(worst), NumCell(p.min_damping), NumCell(worst_damping),
               stable ? Cell{"stable", "pass"} : Cell{"UNSTABLE", "fail"}};
  };
  ctx.html.Table({"loop", "K_p [V/m]", "K_i [V/(m s)]", "K_d [V s/m]", "T_f [s]", "|z| max (nominal)",
                  "|z| max (worst set)", "ζ min (nominal)", "ζ min (worst set)", "verdict"},
                 {gains_row("model file's gains", d.model_gains, d.model_poles, d.model_worst_radius, std::nullopt),
                  gains_row("designed gains", d.gains, d.poles, d.worst_radius, d.worst_damping)});
  ctx.html.Table(GoalTableHeader(), GoalTableRows(d.checks));
  ctx.html.Paragraph("Goals at the design: predicted by the linear loop (margins the worst over the parameter sets), "
                     "measured in the nonlinear quantised loop through the experiment's steps. Linearised at r = " +
                     FormatNumber(d.operating_gap, 4) + " m, Ts = " + FormatNumber(d.Ts, 4) +
                     " s; margins of the loop broken at the " + d.margins.break_point + ".");
  std::vector<Row> margins;
  const std::vector<Row> model = MarginRows(d.model_margins), designed = MarginRows(d.margins);
  for (size_t k = 0; k < designed.size() && k < model.size(); ++k)
    margins.push_back({designed[k][0], model[k][1], designed[k][1], designed[k][2], designed[k][3]});
  ctx.html.Table({"margin", "model file's gains", "designed gains", "unit", "at [rad/s] (designed)"}, margins);
  std::string drawn;
  if (!d.robust_from.empty())
    drawn = ", " + std::to_string(d.robust_sets.size()) + " of them drawn from the uncertainty reported in " +
            d.robust_from + " (maglev design --robust-from)";
  ctx.html.Paragraph("Designed over " + std::to_string(d.parameter_sets) + " parameter set(s)" + drawn + " in " +
                     std::to_string(d.evaluations) + " evaluations (seed " + std::to_string(d.seed) +
                     "); the worst |z| and ζ are over them.");
}

void EquilibriumTable(ReportContext& ctx, const ResultFile& r) {
  ctx.html.Subheading("ring equilibrium: " + r.path);
  std::vector<Row> rows;
  for (const RingEquilibrium& e : r.doc.ring_equilibrium.equilibria)
    rows.push_back({NumCell(e.V_rms), NumCell(e.z0_perturbation), NumCell(e.z0_periodic), NumCell(e.i1_rms),
                    NumCell(e.i1_rms_exact), NumCell(e.i2_rms), NumCell(e.i2_rms_exact),
                    NumCell(e.mean_force_exact), NumCell(e.ripple_amplitude)});
  ctx.html.Table({"V_rms [V]", "z0 eq 44 [m]", "z0 periodic [m]", "i1_rms eq 55 [A]", "i1_rms exact [A]",
                  "i2_rms eq 56 [A]", "i2_rms exact [A]", "mean force exact [N]", "ripple [m]"}, rows);
}

// The scalars of a roots or tuned-LC static-state result.
void KeyValueTable(ReportContext& ctx, const ResultFile& r) {
  ctx.html.Subheading(std::string(KindName(r.kind)) + ": " + r.path);
  std::vector<Row> rows;
  if (r.kind == ResultKind::kRoots) {
    rows.push_back({{"min_slow_damping"}, NumCell(r.doc.roots.modes.min_slow_damping), {""}});
    rows.push_back({{"spectral_abscissa"}, NumCell(r.doc.roots.modes.spectral_abscissa), {""}});
  } else {
    for (const StaticStateMember& m : StaticStateMembers())
      rows.push_back({{m.name}, NumCell(r.doc.lc_static.state.*m.field), {m.unit}});
  }
  ctx.html.Table({"quantity", "value", "unit"}, rows);
}

}  // namespace

void WriteParametersSection(ReportContext& ctx) {
  ctx.html.BeginSection("parameters", "Parameters, uncertainty and identifiability");
  for (const ResultFile& r : ctx.results) {
    if (IsFitKind(r.kind)) FitTables(ctx, r);
    else if (r.kind == ResultKind::kDesign) DesignTables(ctx, r);
    else if (r.kind == ResultKind::kBallDesign) BallDesignTables(ctx, r);
    else if (r.kind == ResultKind::kRingEquilibrium) EquilibriumTable(ctx, r);
    else KeyValueTable(ctx, r);  // roots, tuned-LC static state
  }
  ctx.html.EndSection();
}

}  // namespace maglev::reports
