// Section "parameters": per fit, the parameter table (value, standard error, unit, fixed),
// derived quantities, the correlation matrix, fit statistics, termination and the
// identifiability warnings; the design's gains; the equilibrium and static-state tables.
#include <cmath>

#include "reports/report_context.h"

namespace maglev::reports {
namespace {

using nlohmann::json;

std::string Str(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

Cell NumCell(std::optional<double> v) { return {FormatNumber(v), "num"}; }

// Shade class of |rho|: c0 < 0.5 <= c1 < 0.8 <= c2 < 0.9 <= c3 < 0.95 <= c4 < 0.99 <= c5.
std::string Shade(double rho) {
  const double a = std::fabs(rho);
  const int k = a < 0.5 ? 0 : a < 0.8 ? 1 : a < 0.9 ? 2 : a < 0.95 ? 3 : a < 0.99 ? 4 : 5;
  return "c" + std::to_string(k);
}

void FitTables(ReportContext& ctx, const ResultFile& r) {
  const json& j = r.json;
  ctx.html.Subheading(std::string(KindName(r.kind)) + ": " + r.path);
  if (const json& t = j.value("termination", json()); t.is_object()) {
    const bool converged = t.value("converged", false);
    std::string line = "Termination: " + Str(t, "type") + " after " +
                       FormatNumber(Num(t, "iterations")) + " iterations (" + Str(t, "message") + ")";
    if (converged) ctx.html.Paragraph(line);
    else ctx.html.Warning(line + " — the fit did not converge");
  }
  std::vector<Row> rows;
  for (const auto& [name, p] : j["parameters"].items()) {
    const std::optional<double> value = Num(p, "value"), se = Num(p, "std_error");
    std::optional<double> rel;
    if (value && se && *value != 0.0) rel = 100.0 * *se / std::fabs(*value);
    std::string status = p.value("fixed", false) ? "fixed" : "free";
    Cell status_cell{status};
    if (!p.value("fixed", false) && !p.value("identifiable", true))
      status_cell = {"free, NOT identifiable", "warn"};
    rows.push_back({{name}, NumCell(value), NumCell(se), {FormatNumber(rel, 3), "num"},
                    {Str(p, "unit")}, NumCell(Num(p, "start")), status_cell});
  }
  ctx.html.Table({"parameter", "value", "std error", "std error %", "unit", "start", "status"}, rows);

  if (const json& d = j.value("derived", json()); d.is_object() && !d.empty()) {
    rows.clear();
    for (const auto& [name, q] : d.items())
      rows.push_back({{name}, NumCell(Num(q, "value")), NumCell(Num(q, "std_error")), {Str(q, "unit")}});
    ctx.html.Paragraph("Derived quantities (standard errors by the delta method):");
    ctx.html.Table({"quantity", "value", "std error", "unit"}, rows);
  }

  if (const json& c = j.value("correlation", json()); c.is_object() && c.contains("parameters") &&
                                                      c.contains("matrix") && !c["parameters"].empty()) {
    std::vector<std::string> head = {"correlation"};
    for (const auto& n : c["parameters"]) head.push_back(n.get<std::string>());
    rows.clear();
    for (size_t a = 0; a < c["matrix"].size(); ++a) {
      Row row = {{head.at(a + 1)}};
      for (const auto& x : c["matrix"][a]) {
        if (x.is_number()) row.push_back({FormatNumber(x.get<double>(), 3), Shade(x.get<double>())});
        else row.push_back({"n/a", "warn"});
      }
      rows.push_back(row);
    }
    ctx.html.Table(head, rows);
  }

  if (const json& s = j.value("statistics", json()); s.is_object()) {
    ctx.html.Paragraph("Cost " + FormatNumber(Num(s, "initial_cost")) + " → " +
                       FormatNumber(Num(s, "final_cost")) + " over " + FormatNumber(Num(s, "residuals")) +
                       " residuals; residual variance " + FormatNumber(Num(s, "residual_variance")) + ".");
    if (s.contains("channels") && s["channels"].is_array() && !s["channels"].empty()) {
      rows.clear();
      for (const json& ch : s["channels"]) {
        const std::string unit = Str(ch, "unit");
        std::string sigma = FormatNumber(Num(ch, "sigma"));
        if (ch.value("sigma_estimated", false)) sigma += " (estimated)";
        const std::optional<double> l2 = Num(ch, "relative_l2");
        rows.push_back({{Str(ch, "source")}, {Str(ch, "channel")}, NumCell(Num(ch, "samples")),
                        {sigma + " " + unit, "num"}, {FormatNumber(Num(ch, "rms_residual")) + " " + unit, "num"},
                        NumCell(Num(ch, "chi2_per_sample")),
                        {l2 ? FormatNumber(100.0 * *l2, 4) + " %" : "—", "num"}});
      }
      ctx.html.Table({"source", "channel", "samples", "sigma", "rms residual", "chi2 / sample",
                      "relative L2"}, rows);
    }
  }

  const json& w = j.value("identifiability", json::array());
  if (w.is_array() && !w.empty()) {
    for (const json& x : w)
      ctx.html.Warning("Identifiability (" + Str(x, "kind") + "): " + Str(x, "message") +
                       (Str(x, "remedy").empty() ? "" : " Remedy: " + Str(x, "remedy")));
  } else if (j.contains("identifiability")) {
    ctx.html.Paragraph("Identifiability: no warnings (every free parameter is determined by the data).");
  }
  if (j.contains("notes") && j["notes"].is_array())
    for (const auto& n : j["notes"])
      if (n.is_string()) ctx.html.Note(n.get<std::string>());
}

void DesignTables(ReportContext& ctx, const ResultFile& r) {
  const json& j = r.json;
  ctx.html.Subheading("design: " + r.path);
  std::vector<Row> rows;
  auto gains_row = [&](const std::string& what, const json& d) {
    const json& dp = d.value("dominant_pair", json());
    const bool stable = d.value("stable", false);
    rows.push_back({{what}, NumCell(Num(d, "Kp")), NumCell(Num(d, "T")), NumCell(Num(d, "n")),
                    NumCell(Num(d, "sign")), NumCell(Num(d, "spectral_abscissa")),
                    NumCell(Num(dp, "frequency_hz")), NumCell(Num(dp, "damping_ratio")),
                    d.contains("feasible") ? Cell{d["feasible"].get<bool>() ? "stabilising" : "NOT stabilising",
                                                  d["feasible"].get<bool>() ? "pass" : "fail"}
                                           : Cell{stable ? "stable" : "UNSTABLE", stable ? "pass" : "fail"}});
  };
  if (j.contains("nominal_gains")) gains_row("model file's gains", j["nominal_gains"]);
  for (const json& d : j["by_sign"]) gains_row("designed, sign " + FormatNumber(Num(d, "sign")), d);
  ctx.html.Table({"loop", "K_p [V/A^2]", "T [s]", "n", "sign", "spectral abscissa [1/s]",
                  "dominant pair [Hz]", "damping ratio", "verdict"}, rows);
  std::string drawn;
  if (j.contains("robust_from") && j["robust_from"].contains("results"))
    drawn = ", " + FormatNumber(static_cast<double>(j["robust_from"].value("sets", json::array()).size())) +
            " of them drawn from the uncertainty reported in " +
            j["robust_from"]["results"].get<std::string>() + " (maglev design --robust-from)";
  ctx.html.Paragraph("Designed over " + FormatNumber(Num(j, "parameter_sets")) + " parameter set(s)" +
                     drawn + "; the spectral abscissa of a designed loop is the worst over them.");
}

void EquilibriumTable(ReportContext& ctx, const ResultFile& r) {
  ctx.html.Subheading("ring equilibrium: " + r.path);
  std::vector<Row> rows;
  for (const json& e : r.json)
    rows.push_back({NumCell(Num(e, "V_rms")), NumCell(Num(e, "z0_perturbation")), NumCell(Num(e, "z0_periodic")),
                    NumCell(Num(e, "i1_rms")), NumCell(Num(e, "i1_rms_exact")), NumCell(Num(e, "i2_rms")),
                    NumCell(Num(e, "i2_rms_exact")), NumCell(Num(e, "mean_force_exact")),
                    NumCell(Num(e, "ripple_amplitude"))});
  ctx.html.Table({"V_rms [V]", "z0 eq 44 [m]", "z0 periodic [m]", "i1_rms eq 55 [A]", "i1_rms exact [A]",
                  "i2_rms eq 56 [A]", "i2_rms exact [A]", "mean force exact [N]", "ripple [m]"}, rows);
}

void KeyValueTable(ReportContext& ctx, const ResultFile& r) {
  ctx.html.Subheading(std::string(KindName(r.kind)) + ": " + r.path);
  std::vector<Row> rows;
  const json& units = r.json.value("units", json::object());
  for (const auto& [k, v] : r.json.items())
    if (v.is_number())
      rows.push_back({{k}, NumCell(v.get<double>()), {units.is_object() ? units.value(k, std::string()) : ""}});
  ctx.html.Table({"quantity", "value", "unit"}, rows);
}

}  // namespace

void WriteParametersSection(ReportContext& ctx) {
  ctx.html.BeginSection("parameters", "Parameters, uncertainty and identifiability");
  for (const ResultFile& r : ctx.results) {
    if (IsFitKind(r.kind)) FitTables(ctx, r);
    else if (r.kind == ResultKind::kDesign) DesignTables(ctx, r);
    else if (r.kind == ResultKind::kRingEquilibrium) EquilibriumTable(ctx, r);
    else KeyValueTable(ctx, r);  // roots, tuned-LC static state
  }
  ctx.html.EndSection();
}

}  // namespace maglev::reports
