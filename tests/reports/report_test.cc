// Report content: the quantities read from a results file, the sections and figures of the
// HTML, its self-containment, escaping, input-change detection, and a missing gnuplot.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "common/errors.h"
#include "reports/html.h"
#include "reports/plot.h"
#include "reports/quantities.h"
#include "reports/report.h"
#include "reports/result_file.h"
#include "results/results_json.h"
#include "report_fixtures.h"
#include "test_support.h"

namespace maglev::reports {
namespace {

using maglev::testing::ReadFile;
using maglev::testing::SourcePath;
using maglev::testing::TempDir;

const std::string kFixture = SourcePath("tests/reports/fixtures/exponential_fit.json");

TEST(ResultFile, ClassifiesAndResolvesInputs) {
  const ResultFile r = LoadResultFile(kFixture);
  // The command recorded in the fixture is `maglev fit exponential` (result_file.h).
  EXPECT_EQ(r.kind, ResultKind::kFitExponential);
  ASSERT_EQ(r.inputs.size(), 1u);
  // "mz_curve.csv" is found beside the results file, and its hash matches the recorded one.
  EXPECT_EQ(r.inputs[0].resolved, SourcePath("tests/reports/fixtures/mz_curve.csv"));
  EXPECT_EQ(r.inputs[0].current_hash, r.inputs[0].recorded_hash);
  // A results file of another tool with a parameters table gets the generic kind.
  EXPECT_EQ(LoadResultFile(SourcePath("tests/reports/fixtures/lab_calibration.json")).kind, ResultKind::kFit);
}

TEST(ResultFile, ReadsBothEquilibriumForms) {
  // `maglev equilibrium --json` writes {command, ..., inputs, equilibria: [...]}; maglev before
  // 2026-12-12 wrote the bare array. Both are ring equilibria with the same entries; only the
  // new one records its model file (with the hash the file has now).
  TempDir dir;
  const std::string model = SourcePath("datasets/thomson_ring/maximov2020.toml");
  const std::string now = dir.path() + "/now.json", old = dir.path() + "/old.json";
  ASSERT_EQ(maglev::testing::RunMaglev("equilibrium --model " + model + " --V-rms 120 170 --json " + now).status, 0);
  std::ofstream(old) << nlohmann::json::parse(ReadFile(now))["equilibria"].dump();
  const ResultFile a = LoadResultFile(now), b = LoadResultFile(old);
  EXPECT_EQ(a.kind, ResultKind::kRingEquilibrium);
  EXPECT_EQ(b.kind, ResultKind::kRingEquilibrium);
  // The same equilibria: written again without provenance, the two are the same text.
  ASSERT_EQ(a.doc.ring_equilibrium.equilibria.size(), 2u);
  EXPECT_EQ(ToJsonText(RingEquilibriumResult{"", "", {}, a.doc.ring_equilibrium.equilibria}),
            ToJsonText(RingEquilibriumResult{"", "", {}, b.doc.ring_equilibrium.equilibria}));
  ASSERT_EQ(a.inputs.size(), 1u);
  EXPECT_EQ(a.inputs[0].current_hash, a.inputs[0].recorded_hash);
  EXPECT_TRUE(b.inputs.empty());
  EXPECT_EQ(a.command.rfind("maglev equilibrium", 0), 0u);
}

TEST(Quantities, FitParametersStatisticsAndFlags) {
  const std::vector<Quantity> q = ExtractQuantities(LoadResultFile(kFixture));
  auto find = [&](const std::string& key) -> const Quantity& {
    for (const Quantity& x : q)
      if (x.key == key) return x;
    throw std::runtime_error("no quantity " + key);
  };
  // Values as written in fixtures/exponential_fit.json.
  EXPECT_DOUBLE_EQ(*find("exponential_fit:alpha1").value, 4.6e-4);
  EXPECT_EQ(find("exponential_fit:alpha1").unit, "H");
  EXPECT_DOUBLE_EQ(*find("exponential_fit:beta1.std_error").value, 0.05);
  EXPECT_FALSE(find("exponential_fit:beta2.std_error").value.has_value());  // null: not identifiable
  EXPECT_DOUBLE_EQ(*find("exponential_fit:max_relative_deviation").value, 0.0071);
  EXPECT_DOUBLE_EQ(*find("exponential_fit:channel[mz_curve.csv:M].relative_l2").value, 0.004);
  EXPECT_DOUBLE_EQ(*find("exponential_fit:converged").value, 1.0);
  EXPECT_EQ(find("exponential_fit:converged").unit, "bool");
  for (const Quantity& x : q) EXPECT_EQ(x.key.find("seconds"), std::string::npos) << x.key;  // wall time left out
}

// Every "http://" or "https://" in `html` sits inside an xmlns attribute (SVG namespaces),
// i.e. the document loads nothing from the network.
void ExpectSelfContained(const std::string& html) {
  const std::regex url(R"(https?://)");
  size_t urls = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), url); it != std::sregex_iterator(); ++it) {
    ++urls;
    const size_t at = static_cast<size_t>(it->position());
    const std::string before = html.substr(at >= 20 ? at - 20 : 0, at >= 20 ? 20 : at);
    EXPECT_NE(before.find("xmlns"), std::string::npos) << "external reference: " << html.substr(at, 80);
  }
  EXPECT_GT(urls, 0u);  // the inline SVGs declare their namespace, so the scan did run
  for (const char* tag : {"<script", "<link", "<img", "@import", "src="})
    EXPECT_EQ(html.find(tag), std::string::npos) << tag;
}

TEST(Report, SectionsFiguresAndSelfContainment) {
  TempDir dir;
  const std::vector<std::string> results = testing::ReportFixtureResults(dir);
  ReportOptions o;
  o.results = results;
  o.out = dir.path() + "/report.html";
  o.title = "fixture <rig> & co";
  o.progress = false;
  const ReportOutcome outcome = WriteReport(o);
  const std::string html = ReadFile(o.out);
  // The outline of report_context.h: one section per part of the report.
  for (const char* id : {"summary", "rig", "parameters", "profiles", "traces", "goodness", "mz", "heights", "poles",
                         "verification"})
    EXPECT_NE(html.find(std::string("<section id=\"") + id + "\">"), std::string::npos) << id;
  EXPECT_EQ(html.find("<section id=\"regression\">"), std::string::npos);  // no baseline given
  EXPECT_LT(html.find("<section id=\"summary\">"), html.find("<section id=\"rig\">"));  // the first screen
  // Figures: curve fit + residual, the fit's correlation heat map, M(z), heights, two pole maps,
  // one verification run.
  EXPECT_EQ(outcome.figures, 8u);
  size_t svgs = 0;
  for (size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) ++svgs;
  EXPECT_EQ(svgs, outcome.figures);
  EXPECT_NE(html.find("Produced by GNUPLOT"), std::string::npos);  // drawn by gnuplot
  ExpectSelfContained(html);
  // Text from the files is escaped: the title and the fixture's warning carry < > &.
  EXPECT_NE(html.find("fixture &lt;rig&gt; &amp; co"), std::string::npos);
  EXPECT_NE(html.find("&lt;rho = -0.995&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(html.find("<rho"), std::string::npos);
  // The parameter table has the fixture's standard error and flags beta2 as not identifiable.
  EXPECT_NE(html.find("0.05</td>"), std::string::npos);
  EXPECT_NE(html.find("NOT identifiable"), std::string::npos);
  // The input's hash is shown and unchanged.
  const ResultFile fit = LoadResultFile(kFixture);
  EXPECT_NE(html.find(*fit.inputs[0].recorded_hash), std::string::npos);
}

TEST(Report, TunedLcIdentificationShowsItsChannels) {
  // A tuned_lc identify run with --fitted-traces: the trace section draws each measured
  // channel (i, x) and its residual, i.e. 4 figures, from the t,e,i,x files; the goodness
  // section adds one: the residual autocorrelation of both channels.
  TempDir dir;
  const std::string model = SourcePath("datasets/tuned_lc/jin_higuchi1996.toml");
  const std::string trace = dir.path() + "/lc.csv", json = dir.path() + "/r.json";
  ASSERT_EQ(maglev::testing::RunMaglev("simulate --model " + model + " --duration 0.05 --out " + trace).status, 0);
  const auto id = maglev::testing::RunMaglev("identify --model " + model + " --trace " + trace +
                                     " --free R --noise i=0.001,x=1e-9 --json " + json +
                                     " --fitted-traces " + dir.path() + "/fitted");
  ASSERT_EQ(id.status, 0) << id.output;
  ReportOptions o;
  o.results = {json};
  o.out = dir.path() + "/r.html";
  o.progress = false;
  EXPECT_EQ(WriteReport(o).figures, 5u);
  const std::string html = ReadFile(o.out);
  EXPECT_NE(html.find("residual autocorrelation"), std::string::npos);
  EXPECT_NE(html.find("Measured i of"), std::string::npos);
  EXPECT_NE(html.find("Measured x of"), std::string::npos);
  EXPECT_NE(html.find("first 0.02 s"), std::string::npos);  // 8 periods of the 400 Hz carrier
}

TEST(Report, ProfilesAreDrawnBesideTheirIntervals) {
  // maglev identify --profile all on a tuned_lc trace (R and C free, from i and x): the
  // results' profiles block becomes the "profiles" section, one figure per profiled parameter
  // with the threshold, the Gaussian approximation and the likelihood-ratio interval, and a
  // table of both intervals; the terminal output lists the intervals too.
  TempDir dir;
  const std::string model = SourcePath("datasets/tuned_lc/jin_higuchi1996.toml");
  const std::string trace = dir.path() + "/lc.csv", json = dir.path() + "/r.json";
  ASSERT_EQ(maglev::testing::RunMaglev("simulate --model " + model + " --duration 0.05 --noise i=0.001,x=1e-9 "
                                       "--seed 2 --out " + trace).status, 0);
  const auto id = maglev::testing::RunMaglev("identify --model " + model + " --trace " + trace +
                                             " --free R,C --noise i=0.001,x=1e-9 --profile all "
                                             "--profile-points 3 --json " + json);
  ASSERT_EQ(id.status, 0) << id.output;
  EXPECT_NE(id.output.find("profiles: 95 % likelihood-ratio intervals"), std::string::npos) << id.output;
  ReportOptions o;
  o.results = {json};
  o.out = dir.path() + "/r.html";
  o.progress = false;
  // No fitted traces written: the correlation heat map of R and C, the two profiles and the
  // goodness section's autocorrelation.
  EXPECT_EQ(WriteReport(o).figures, 4u);
  const std::string html = ReadFile(o.out);
  EXPECT_NE(html.find("<section id=\"profiles\">"), std::string::npos);
  for (const char* text : {"profile of R", "profile of C", "likelihood-ratio interval", "threshold 3.84",
                           "Gaussian: reaches it at +-1.96 sigma", "LR lower"})
    EXPECT_NE(html.find(text), std::string::npos) << text;
  EXPECT_EQ(LoadResultFile(json).doc.fit.profiles.parameters.size(), 2u);
}

TEST(Report, PlanSectionDrawsEachCandidatesPredictedPrecision) {
  // A plan result (3 candidates, 4 free parameters, --verify 3): the "plan" section draws one
  // bar chart whose bars are the predicted relative sd of every determined (candidate,
  // parameter) pair and whose crosses are the replicated fits' sd; its caption says what to
  // look at; a sentence names the best candidate per criterion as the JSON's "best" block does.
  TempDir dir;
  const std::string json = testing::PlanFixtureResult(dir);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  ReportOptions o;
  o.results = {json};
  o.out = dir.path() + "/r.html";
  o.progress = false;
  WriteReport(o);  // (the rig's M(z) and heights are drawn too, from the model the plan recorded)
  const std::string html = ReadFile(o.out);
  const size_t section = html.find("<section id=\"plan\">");
  ASSERT_NE(section, std::string::npos);
  const std::string plan = html.substr(section, html.find("</section>", section) - section);
  size_t svgs = 0;
  for (size_t at = plan.find("<svg"); at != std::string::npos; at = plan.find("<svg", at + 1)) ++svgs;
  EXPECT_EQ(svgs, 1u);  // the bar chart
  for (const char* text : {"Look at the tallest bar of each group", "Crosses: the sd that 3 simulated",
                           "achieved sd of the replicated fits"})
    EXPECT_NE(plan.find(text), std::string::npos) << text;
  const std::string best = "Best by D: " + j["best"]["D"].get<std::string>() + "; best by A: " +
                           j["best"]["A"].get<std::string>() + "; best by E: " + j["best"]["E"].get<std::string>();
  EXPECT_NE(plan.find(best), std::string::npos) << best;
  // The script gnuplot drew: one box per determined pair at its relative sd in per cent.
  const ResultFile r = LoadResultFile(json);
  size_t determined = 0;
  for (const PlannedCandidate& c : r.doc.plan.candidates)
    for (const PlannedParameter& p : c.parameters) determined += p.std_error.has_value();
  EXPECT_EQ(determined, 12u);  // 3 candidates x 4 parameters, all determined by these experiments
  const nlohmann::json& first = j["candidates"][0]["parameters"][2];  // R2 today: about 104 %
  EXPECT_NEAR(first["relative_std_error"].get<double>(), 1.04, 0.05);
  // The summary names the plan too.
  EXPECT_NE(html.find("plan (" + json + "): 3 candidate experiment(s)"), std::string::npos);
}

TEST(Report, BallDesignSectionsShowTheZPlaneAndTheVerification) {
  // A ball design result (maglev design --verify on the Quanser rig): the summary has its one
  // line, the parameters section its gains and constraints, the pole map section one z-plane
  // figure with the unit circle, and the verification section the recorded figures and
  // verdict. The expected numbers and verdict are the results file's own (read with nlohmann,
  // independently of the results layer).
  TempDir dir;
  const std::string json = testing::BallDesignFixtureResult(dir);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(json));
  ASSERT_EQ(LoadResultFile(json).kind, ResultKind::kBallDesign);
  ReportOptions o;
  o.results = {json};
  o.out = dir.path() + "/r.html";
  o.progress = false;
  WriteReport(o);
  const std::string html = ReadFile(o.out);
  const auto section = [&](const std::string& id) {
    const size_t at = html.find("<section id=\"" + id + "\">");
    EXPECT_NE(at, std::string::npos) << id;
    return at == std::string::npos ? std::string() : html.substr(at, html.find("</section>", at) - at);
  };
  const bool passes = j["verify"]["passes"].get<bool>();
  const std::string summary = section("summary");
  EXPECT_NE(summary.find("ball design (" + json + "): worst spectral radius " +
                         FormatNumber(j["model_worst_spectral_radius"].get<double>(), 5) + " → " +
                         FormatNumber(j["worst_spectral_radius"].get<double>(), 5)),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find(passes ? "verification passes, every goal met" : "verification FAILS"), std::string::npos);
  EXPECT_NE(summary.find("Ms "), std::string::npos) << summary;  // a verdict per goal
  const std::string parameters = section("parameters");
  for (const char* text : {"model file&#39;s gains", "designed gains", "gain margin, gain rising", "phase margin",
                           "sensitivity peak Ms", "Goals at the design"})
    EXPECT_NE(parameters.find(text), std::string::npos) << text;
  EXPECT_NE(parameters.find(FormatNumber(j["gains"]["Kp"].get<double>())), std::string::npos);
  EXPECT_NE(parameters.find(FormatNumber(j["model_gains"]["Kp"].get<double>())), std::string::npos);
  const std::string poles = section("poles");
  size_t svgs = 0;
  for (size_t at = poles.find("<svg"); at != std::string::npos; at = poles.find("<svg", at + 1)) ++svgs;
  // The z-plane map and its zoom around z = 1 (the designed poles that count lie at |z| ≈ 0.9,
  // docs/ball_levitator_design.md); no tuned-LC design or roots given, so no s-plane map.
  EXPECT_EQ(svgs, 2u);
  for (const char* text : {"z-plane", "unit circle |z| = 1", "Re z", "Im z"})
    EXPECT_NE(poles.find(text), std::string::npos) << text;
  EXPECT_EQ(poles.find("No design or roots results were given"), std::string::npos);
  const std::string verification = section("verification");
  EXPECT_NE(verification.find(passes ? "Verification passes" : "Verification FAILS"), std::string::npos);
  for (const char* key : {"measured_decay_per_sample", "predicted_decay_per_sample"})
    EXPECT_NE(verification.find(FormatNumber(j["verify"][key].get<double>(), 5)), std::string::npos) << key;
  for (const auto& k : j["verify"]["steps"]) {  // every step, measured beside predicted
    EXPECT_NE(verification.find(FormatNumber(100.0 * k["overshoot"].get<double>(), 4)), std::string::npos);
    EXPECT_NE(verification.find(FormatNumber(100.0 * k["predicted"]["overshoot"].get<double>(), 4)), std::string::npos);
    EXPECT_NE(verification.find(FormatNumber(k["u_max"].get<double>(), 4)), std::string::npos);
  }
  for (const auto& g : j["verify"]["checks"]) EXPECT_NE(verification.find(g["name"].get<std::string>()), std::string::npos);

  // Its regression quantities: the values of the file, under their keys.
  const std::vector<Quantity> q = ExtractQuantities(LoadResultFile(json));
  const auto find = [&](const std::string& name) {
    for (const Quantity& x : q)
      if (x.key == "ball_design:" + name) return x.value.value_or(NAN);
    ADD_FAILURE() << "no quantity " << name;
    return static_cast<double>(NAN);
  };
  EXPECT_DOUBLE_EQ(find("worst_spectral_radius"), j["worst_spectral_radius"].get<double>());
  EXPECT_DOUBLE_EQ(find("worst_damping"), j["worst_damping"].get<double>());
  EXPECT_DOUBLE_EQ(find("gains.Kp"), j["gains"]["Kp"].get<double>());
  EXPECT_DOUBLE_EQ(find("gains.Ki"), j["gains"]["Ki"].get<double>());
  EXPECT_DOUBLE_EQ(find("gains.Kd"), j["gains"]["Kd"].get<double>());
  EXPECT_DOUBLE_EQ(find("worst_step_overshoot"), j["worst_step_overshoot"].get<double>());
  EXPECT_DOUBLE_EQ(find("worst_margins.Ms"), j["worst_margins"]["Ms"].get<double>());
  EXPECT_DOUBLE_EQ(find("verify.overshoot"), j["verify"]["overshoot"].get<double>());
  EXPECT_DOUBLE_EQ(find("verify.measured_decay_per_sample"), j["verify"]["measured_decay_per_sample"].get<double>());
  EXPECT_DOUBLE_EQ(find("verify.passes"), passes ? 1.0 : 0.0);
}

TEST(Report, ABallDesignWithoutVerifySaysSo) {
  // A ball design without --verify (the fixture's file with its verify block removed): the
  // verification section says there is none; the pole map still draws the z-plane.
  TempDir dir;
  nlohmann::json j = nlohmann::json::parse(ReadFile(testing::BallDesignFixtureResult(dir)));
  j.erase("verify");
  const std::string json = dir.path() + "/unverified.json";
  std::ofstream(json) << j.dump(2);
  ReportOptions o;
  o.results = {json};
  o.out = dir.path() + "/r.html";
  o.progress = false;
  WriteReport(o);
  const std::string html = ReadFile(o.out);
  EXPECT_NE(html.find(json + " has no verify block (run maglev design with --verify)."), std::string::npos);
  EXPECT_NE(html.find("not verified (run maglev design with --verify)"), std::string::npos);
  EXPECT_NE(html.find("unit circle |z| = 1"), std::string::npos);
}

TEST(Report, ChangedInputIsFlagged) {
  TempDir dir;
  // A copy of the fixture whose data file has changed since the (recorded) run.
  std::filesystem::copy(kFixture, dir.path() + "/exponential_fit.json");
  std::ofstream(dir.path() + "/mz_curve.csv") << ReadFile(SourcePath("tests/reports/fixtures/mz_curve.csv"))
                                               << "0.21,1e-4\n";
  ReportOptions o;
  o.results = {dir.path() + "/exponential_fit.json"};
  o.out = dir.path() + "/r.html";
  o.progress = false;
  WriteReport(o);
  EXPECT_NE(ReadFile(o.out).find("CHANGED since the run"), std::string::npos);
}

TEST(Report, MissingGnuplotIsASolverError) {
  TempDir empty;
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", empty.path().c_str(), 1);  // no gnuplot on PATH
  Plot p;
  p.series = {{"s", {0.0, 1.0}, {0.0, 1.0}}};
  try {
    RenderPlot(p, "x");
    setenv("PATH", path.c_str(), 1);
    FAIL() << "no error";
  } catch (const SolverError& e) {
    setenv("PATH", path.c_str(), 1);
    // gnuplot.h: the message says gnuplot is missing and how to install it.
    EXPECT_NE(std::string(e.what()).find("gnuplot is not installed"), std::string::npos) << e.what();
  }
}

TEST(Report, GnuplotErrorIsASolverErrorWithItsDiagnostics) {
  Plot p;
  p.series = {{"s", {0.0, 1.0}, {0.0, 1.0}}};
  p.xrange = std::make_pair(1.0, 1.0);  // an empty x range: gnuplot refuses to plot
  try {
    RenderPlot(p, "x");
    FAIL() << "no error";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot failed"), std::string::npos) << e.what();
  }
}

}  // namespace
TEST(Report, AParameterOnABoundShowsNoTwoSidedInterval) {
  // An identify result whose R1 ended on its lower bound with a standard error of 0.0123 Ohm:
  // the parameter table says so and does not show that standard error as an interval (the
  // profile gives the one-sided one); beta, inside its box, keeps its standard error.
  TempDir dir;
  FitReport r;
  r.command = "maglev identify --model m.toml --free R1,beta";
  r.converged = true;
  r.termination = "CONVERGENCE";
  r.parameters = {{"R1", "Ohm", 10.2, 9.0, 0.0123, false, true, "lower"},
                  {"beta", "kg/s", 0.404, 0.5, 0.00456, false, true, ""}};
  const std::string json = dir.File("r.json", ToJsonText(r));
  ReportOptions o;
  o.results = {json};
  o.out = dir.path() + "/r.html";
  o.progress = false;
  WriteReport(o);
  const std::string html = ReadFile(o.out);
  EXPECT_NE(html.find("free, on its lower bound: no two-sided interval"), std::string::npos);
  EXPECT_EQ(html.find("0.0123"), std::string::npos);
  EXPECT_NE(html.find("0.00456"), std::string::npos);
}

}  // namespace maglev::reports
