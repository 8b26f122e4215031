// The results layer (results/results_json.h): each result kind written by ToJsonText and
// read back by ReadResults gives the struct it was written from; bad files are named with
// the key at fault.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <tuple>

#include "common/errors.h"
#include "results/results_json.h"
#include "test_support.h"

namespace maglev {
namespace {

using testing::TempDir;

// Writes `text` into `dir` as `name` and reads it back.
ResultsDocument RoundTrip(const TempDir& dir, const std::string& name, const std::string& text) {
  return ReadResults(dir.File(name, text));
}

std::string InputFile(const TempDir& dir) { return dir.File("model.toml", "system = \"tuned_lc\"\n"); }

void ExpectRootsEqual(const std::vector<std::complex<double>>& a, const std::vector<std::complex<double>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_DOUBLE_EQ(a[k].real(), b[k].real());
    EXPECT_DOUBLE_EQ(a[k].imag(), b[k].imag());
  }
}

// Every recorded member of the modes (omega is not recorded).
void ExpectModesEqual(const TunedLcModes& a, const TunedLcModes& b) {
  ExpectRootsEqual(a.roots, b.roots);
  ExpectRootsEqual(a.true_roots, b.true_roots);
  ExpectRootsEqual(a.spurious_roots, b.spurious_roots);
  EXPECT_DOUBLE_EQ(a.spectral_abscissa, b.spectral_abscissa);
  ASSERT_EQ(a.dominant_pair.has_value(), b.dominant_pair.has_value());
  if (a.dominant_pair) ExpectRootsEqual({*a.dominant_pair}, {*b.dominant_pair});
  EXPECT_DOUBLE_EQ(a.min_slow_damping, b.min_slow_damping);
}

void ExpectGainsEqual(const TunedLcGains& a, const TunedLcGains& b) {
  EXPECT_DOUBLE_EQ(a.Kp, b.Kp);
  EXPECT_DOUBLE_EQ(a.T, b.T);
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.sign, b.sign);
}

TunedLcModes SampleModes(double T) {
  TunedLcModes m;
  m.true_roots = {{-3.5, 80.25}, {-3.5, -80.25}, {-120.0, 0.0}};
  m.spurious_roots = {{-1.0 / T, 0.0}};
  m.roots = {m.true_roots[0], m.true_roots[1], m.spurious_roots[0], m.true_roots[2]};
  m.spectral_abscissa = -3.5;
  m.dominant_pair = m.true_roots[0];
  m.min_slow_damping = 0.0436;
  return m;
}

TEST(ResultsJson, FitReportRoundTrip) {
  TempDir dir;
  FitReport r;
  r.command = "maglev identify --model m.toml --free R1,beta";
  r.inputs = {InputFile(dir)};
  r.converged = true;
  r.termination = "CONVERGENCE";
  r.message = "Function tolerance reached";
  r.iterations = 7;
  r.initial_cost = 12.5;
  r.final_cost = 0.125;
  r.residuals = 400;
  r.residual_variance = 6.3e-4;
  r.seconds = 1.5;
  // The JSON's parameter table is keyed by name: it is read back in name order.
  r.parameters = {{"R1", "Ohm", 10.2, 9.0, 0.01, false, true, "lower"},
                  {"beta", "kg/s", 0.404, 0.5, std::nullopt, false, false, ""},
                  {"m", "kg", 0.053, 0.053, std::nullopt, true, true, ""}};
  r.correlation_names = {"R1", "beta"};
  r.correlation.resize(2, 2);
  r.correlation << 1.0, NAN, NAN, 1.0;
  ChannelGoodness g;
  g.dof = 198.5;
  g.noise_ratio = 0.98;
  g.noise_ratio_limit = 1.1;
  g.lags = 20;
  g.band = 0.18;
  g.max_autocorrelation = 0.21;
  g.lags_outside_band = 1;
  g.whiteness_p = 0.2;
  g.input_max_correlation = 0.05;
  g.input_p = 0.6;
  g.misfit = true;
  g.reason = "a reason";
  r.channels = {{"a.csv", "i1", "A", 200, 0.05, true, 0.049, 0.96, 0.012, 87.5, g}};
  r.derived = {{"L_e", "H", 0.0192, 1e-5}};
  r.identifiability = {{"no_effect", {"beta"}, "beta has no effect", "measure z"}};
  r.notes = {"estimated noise of i1"};
  StartOutcome s;
  s.start = {9.0, 0.5};
  s.final = {10.2, 0.404};
  s.initial_cost = 12.5;
  s.final_cost = 0.125;
  s.converged = true;
  s.termination = "CONVERGENCE";
  s.message = "";
  s.iterations = 7;
  r.starts = {s};

  const ResultsDocument doc = RoundTrip(dir, "fit.json", ToJsonText(r));
  EXPECT_EQ(doc.kind, ResultKind::kIdentify);
  EXPECT_EQ(doc.command, r.command);
  EXPECT_EQ(doc.version, MAGLEV_VERSION);
  ASSERT_EQ(doc.inputs.size(), 1u);
  EXPECT_EQ(doc.inputs[0].path, r.inputs[0]);
  EXPECT_TRUE(doc.inputs[0].fnv1a64.has_value());
  EXPECT_TRUE(doc.fit_sections.statistics && doc.fit_sections.termination && doc.fit_sections.identifiability);
  const FitReport& b = doc.fit;
  EXPECT_EQ(b.command, r.command);
  EXPECT_EQ(b.inputs, r.inputs);
  EXPECT_EQ(b.converged, r.converged);
  EXPECT_EQ(b.termination, r.termination);
  EXPECT_EQ(b.message, r.message);
  EXPECT_EQ(b.iterations, r.iterations);
  EXPECT_DOUBLE_EQ(b.initial_cost, r.initial_cost);
  EXPECT_DOUBLE_EQ(b.final_cost, r.final_cost);
  EXPECT_EQ(b.residuals, r.residuals);
  EXPECT_DOUBLE_EQ(b.residual_variance, r.residual_variance);
  EXPECT_DOUBLE_EQ(b.seconds, r.seconds);
  ASSERT_EQ(b.parameters.size(), r.parameters.size());
  for (size_t k = 0; k < r.parameters.size(); ++k) {
    const FitParameter &x = r.parameters[k], &y = b.parameters[k];
    EXPECT_EQ(y.name, x.name);
    EXPECT_EQ(y.unit, x.unit);
    EXPECT_DOUBLE_EQ(y.value, x.value);
    EXPECT_DOUBLE_EQ(y.start, x.start);
    EXPECT_EQ(y.std_error, x.std_error);
    EXPECT_EQ(y.fixed, x.fixed);
    EXPECT_EQ(y.identifiable, x.identifiable);
    EXPECT_EQ(y.at_bound, x.at_bound);
  }
  EXPECT_EQ(b.correlation_names, r.correlation_names);
  ASSERT_EQ(b.correlation.rows(), 2);
  ASSERT_EQ(b.correlation.cols(), 2);
  EXPECT_DOUBLE_EQ(b.correlation(0, 0), 1.0);
  EXPECT_TRUE(std::isnan(b.correlation(0, 1)));  // not identifiable: null in the JSON
  ASSERT_EQ(b.channels.size(), 1u);
  const ChannelStatistics &c = r.channels[0], &d = b.channels[0];
  EXPECT_EQ(d.source, c.source);
  EXPECT_EQ(d.channel, c.channel);
  EXPECT_EQ(d.unit, c.unit);
  EXPECT_EQ(d.samples, c.samples);
  EXPECT_DOUBLE_EQ(d.sigma, c.sigma);
  EXPECT_EQ(d.sigma_estimated, c.sigma_estimated);
  EXPECT_DOUBLE_EQ(d.rms_residual, c.rms_residual);
  EXPECT_DOUBLE_EQ(d.chi2_per_sample, c.chi2_per_sample);
  EXPECT_DOUBLE_EQ(d.relative_l2, c.relative_l2);
  EXPECT_EQ(d.fit_percent, c.fit_percent);
  ASSERT_TRUE(d.goodness.has_value());
  EXPECT_DOUBLE_EQ(d.goodness->dof, g.dof);
  EXPECT_EQ(d.goodness->chi2_p_value, g.chi2_p_value);  // absent: sigma was estimated
  EXPECT_EQ(d.goodness->noise_ratio, g.noise_ratio);
  EXPECT_EQ(d.goodness->noise_ratio_limit, g.noise_ratio_limit);
  EXPECT_EQ(d.goodness->lags, g.lags);
  EXPECT_DOUBLE_EQ(d.goodness->band, g.band);
  EXPECT_DOUBLE_EQ(d.goodness->max_autocorrelation, g.max_autocorrelation);
  EXPECT_EQ(d.goodness->lags_outside_band, g.lags_outside_band);
  EXPECT_DOUBLE_EQ(d.goodness->whiteness_p, g.whiteness_p);
  EXPECT_EQ(d.goodness->input_max_correlation, g.input_max_correlation);
  EXPECT_EQ(d.goodness->input_p, g.input_p);
  EXPECT_EQ(d.goodness->misfit, g.misfit);
  EXPECT_EQ(d.goodness->reason, g.reason);
  ASSERT_EQ(b.derived.size(), 1u);
  EXPECT_EQ(b.derived[0].name, "L_e");
  EXPECT_EQ(b.derived[0].unit, "H");
  EXPECT_DOUBLE_EQ(b.derived[0].value, 0.0192);
  EXPECT_EQ(b.derived[0].std_error, r.derived[0].std_error);
  ASSERT_EQ(b.identifiability.size(), 1u);
  EXPECT_EQ(b.identifiability[0].kind, "no_effect");
  EXPECT_EQ(b.identifiability[0].parameters, r.identifiability[0].parameters);
  EXPECT_EQ(b.identifiability[0].message, r.identifiability[0].message);
  EXPECT_EQ(b.identifiability[0].remedy, r.identifiability[0].remedy);
  EXPECT_EQ(b.notes, r.notes);
  ASSERT_EQ(b.starts.size(), 1u);
  EXPECT_EQ(b.starts[0].start, s.start);
  EXPECT_EQ(b.starts[0].final, s.final);
  EXPECT_DOUBLE_EQ(b.starts[0].initial_cost, s.initial_cost);
  EXPECT_DOUBLE_EQ(b.starts[0].final_cost, s.final_cost);
  EXPECT_EQ(b.starts[0].converged, s.converged);
  EXPECT_EQ(b.starts[0].termination, s.termination);
  EXPECT_EQ(b.starts[0].iterations, s.iterations);
  // Written again, the document is the same text.
  EXPECT_EQ(ToJsonText(b), ToJsonText(r));
}

TEST(ResultsJson, DirectionsBlockRoundTrip) {
  // The `directions` block alone (identify/uncertainty.h fills it): a null direction (no
  // standard error, written null) and a determined one, read back member by member.
  TempDir dir;
  FitReport r;
  r.command = "maglev identify --model m.toml --free p1,p2,o";
  r.inputs = {InputFile(dir)};
  r.parameters = {{"p1", "1", 2.0, 2.0, std::nullopt, false, false, ""},
                  {"p2", "1", 3.0, 3.0, std::nullopt, false, false, ""},
                  {"o", "m", 1e-3, 0.0, 1e-5, false, true, ""}};
  FitDirections& d = r.directions.emplace();
  d.parameters = {"p1", "p2", "o"};
  d.scale = {0.0, 0.0, 0.01};
  d.threshold = 0.1;
  d.directions = {{{M_SQRT1_2, -M_SQRT1_2, 0.0}, "p1·p2⁻¹", {1.0, -1.0, 0.0}, std::nullopt, std::nullopt, true},
                  {{0.0, 0.0, 1.0}, "o", {0.0, 0.0, 1.0}, 1e-3, 1e-3, false}};
  const ResultsDocument doc = RoundTrip(dir, "fit.json", ToJsonText(r));
  ASSERT_TRUE(doc.fit.directions.has_value());
  const FitDirections& b = *doc.fit.directions;
  EXPECT_EQ(b.parameters, d.parameters);
  EXPECT_EQ(b.scale, d.scale);
  EXPECT_EQ(b.threshold, d.threshold);
  ASSERT_EQ(b.directions.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(b.directions[k].combination, d.directions[k].combination);
    EXPECT_EQ(b.directions[k].components, d.directions[k].components);
    EXPECT_EQ(b.directions[k].exponents, d.directions[k].exponents);
    EXPECT_EQ(b.directions[k].std_error, d.directions[k].std_error);
    EXPECT_EQ(b.directions[k].combination_std_error, d.directions[k].combination_std_error);
    EXPECT_EQ(b.directions[k].poorly_determined, d.directions[k].poorly_determined);
  }
  EXPECT_EQ(ToJsonText(doc.fit), ToJsonText(r));
  // A file without the block reads back without directions.
  r.directions.reset();
  EXPECT_FALSE(RoundTrip(dir, "plain.json", ToJsonText(r)).fit.directions.has_value());
}

// A profiles block as identify writes it: one profile crossing on both sides, one open above
// (practically non-identifiable, no upper end, no standard error).
LikelihoodProfiles SampleProfiles() {
  LikelihoodProfiles p;
  p.level = 0.95;
  p.threshold = 3.841458820694124;
  p.rule = "chi2(1)";
  p.seconds = 2.5;
  ParameterProfile a;
  a.name = "R1";
  a.unit = "Ohm";
  a.value = 10.2;
  a.std_error = 0.01;
  a.gaussian_lower = 10.18;
  a.gaussian_upper = 10.22;
  a.points = {{10.17, 4.5}, {10.19, 1.0}, {10.2, 0.0}, {10.21, 1.1}, {10.23, 4.2}};
  a.lower = {10.181, "threshold", 4.5, "crossed the threshold"};
  a.upper = {10.219, "threshold", 4.2, "crossed the threshold"};
  a.verdict = "identifiable";
  a.solves = 9;
  ParameterProfile b;
  b.name = "y.offset";
  b.unit = "m";
  b.log_coordinate = false;
  b.value = 1e-3;
  b.points = {{0.0, 2.0}, {1e-3, 0.0}, {2e-3, 0.01}};
  b.lower = {-1e-4, "threshold", 4.0, "crossed the threshold"};
  b.upper = {std::nullopt, "bound", 0.01, "the profile stays below the threshold up to the upper bound"};
  b.verdict = "practically_non_identifiable";
  b.solves = 4;
  b.resolved = 1;
  p.parameters = {a, b};
  return p;
}

void ExpectSideEqual(const ProfileSide& a, const ProfileSide& b) {
  EXPECT_EQ(a.end, b.end);
  EXPECT_EQ(a.termination, b.termination);
  EXPECT_DOUBLE_EQ(a.max_delta, b.max_delta);
  EXPECT_EQ(a.message, b.message);
}

TEST(ResultsJson, ProfilesBlockRoundTrip) {
  TempDir dir;
  FitReport r;
  r.command = "maglev identify --model m.toml --free R1,y.offset --profile all";
  r.parameters = {{"R1", "Ohm", 10.2, 9.0, 0.01, false, true, ""}};
  r.profiles = SampleProfiles();
  const FitReport b = RoundTrip(dir, "p.json", ToJsonText(r)).fit;
  const LikelihoodProfiles& x = r.profiles;
  const LikelihoodProfiles& y = b.profiles;
  EXPECT_DOUBLE_EQ(y.level, x.level);
  EXPECT_DOUBLE_EQ(y.threshold, x.threshold);
  EXPECT_EQ(y.rule, x.rule);
  EXPECT_DOUBLE_EQ(y.seconds, x.seconds);
  ASSERT_EQ(y.parameters.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const ParameterProfile &p = x.parameters[k], &q = y.parameters[k];
    EXPECT_EQ(q.name, p.name);
    EXPECT_EQ(q.unit, p.unit);
    EXPECT_EQ(q.log_coordinate, p.log_coordinate);
    EXPECT_DOUBLE_EQ(q.value, p.value);
    EXPECT_EQ(q.std_error, p.std_error);
    EXPECT_EQ(q.gaussian_lower, p.gaussian_lower);
    EXPECT_EQ(q.gaussian_upper, p.gaussian_upper);
    ASSERT_EQ(q.points.size(), p.points.size());
    for (size_t i = 0; i < p.points.size(); ++i) {
      EXPECT_DOUBLE_EQ(q.points[i].value, p.points[i].value);
      EXPECT_DOUBLE_EQ(q.points[i].delta, p.points[i].delta);
    }
    ExpectSideEqual(q.lower, p.lower);
    ExpectSideEqual(q.upper, p.upper);
    EXPECT_EQ(q.verdict, p.verdict);
    EXPECT_EQ(q.solves, p.solves);
    EXPECT_EQ(q.resolved, p.resolved);
  }
  // Without profiles no block is written, and none is read.
  r.profiles = {};
  EXPECT_EQ(ToJsonText(r).find("\"profiles\""), std::string::npos);
  EXPECT_TRUE(RoundTrip(dir, "q.json", ToJsonText(r)).fit.profiles.parameters.empty());
  // A bad verdict or termination is named with its key.
  r.profiles = SampleProfiles();
  r.profiles.parameters[0].verdict = "maybe";
  try {
    RoundTrip(dir, "v.json", ToJsonText(r));
    ADD_FAILURE() << "no error for a bad verdict";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("profiles.parameters[0].verdict"), std::string::npos) << e.what();
  }
}

TEST(ResultsJson, CurveFitKindsFollowTheCommand) {
  TempDir dir;
  FitReport r;
  for (const char* name : {"L_inf", "alpha1", "alpha2", "beta1", "beta2", "delta", "gamma", "k1", "k2"})
    r.parameters.push_back({name, "", 1.0, 1.0, 0.1, false, true, ""});  // the curves' parameters
  r.inputs = {InputFile(dir)};
  const std::pair<const char*, ResultKind> kinds[] = {
      {"maglev fit exponential --curve c.csv", ResultKind::kFitExponential},
      {"maglev fit semi-empirical --heights h.csv", ResultKind::kFitSemiEmpirical},
      {"maglev fit inductance-gap --data l.csv", ResultKind::kFitInductanceGap},
      {"lab-tool calibrate", ResultKind::kFit}};
  for (const auto& [command, kind] : kinds) {
    r.command = command;
    EXPECT_EQ(RoundTrip(dir, "f.json", ToJsonText(r)).kind, kind) << command;
  }
}

TEST(ResultsJson, CurveFitIntervalsRoundTrip) {
  // The intervals block of a curve fit is read back as written; a bound that is not a pair
  // is an error naming the key.
  TempDir dir;
  FitReport r;
  r.command = "maglev fit semi-empirical --heights h.csv --sigma 4.3";
  r.inputs = {InputFile(dir)};
  r.parameters = {{"delta", "V", 41.0, 40.0, 6.0, false, true, ""},
                  {"gamma", "V/m", 1377.9, 1300.0, 80.0, false, true, ""}};
  FitIntervals& iv = r.intervals.emplace();
  iv.noise_model = "absolute";
  iv.sigma = 4.3;
  iv.dof = 8.0;
  iv.distribution = "normal";
  iv.quantile = 1.959963984540054;
  iv.chi2 = 9.5;
  iv.chi2_per_dof = 9.5 / 8.0;
  iv.chi2_p_value = 0.3;
  iv.intervals = {{"gamma", 1221.1, 1534.7}};
  const FitReport b = RoundTrip(dir, "f.json", ToJsonText(r)).fit;
  ASSERT_TRUE(b.intervals.has_value());
  EXPECT_EQ(b.intervals->noise_model, "absolute");
  EXPECT_EQ(b.intervals->sigma, 4.3);
  EXPECT_EQ(b.intervals->dof, 8.0);
  EXPECT_EQ(b.intervals->level, 0.95);
  EXPECT_EQ(b.intervals->distribution, "normal");
  EXPECT_EQ(b.intervals->quantile, iv.quantile);
  EXPECT_EQ(b.intervals->chi2, 9.5);
  EXPECT_EQ(b.intervals->chi2_p_value, 0.3);
  ASSERT_EQ(b.intervals->intervals.size(), 1u);
  EXPECT_EQ(b.intervals->intervals[0].name, "gamma");
  EXPECT_EQ(b.intervals->intervals[0].lower, 1221.1);
  EXPECT_EQ(b.intervals->intervals[0].upper, 1534.7);
  r.intervals.reset();
  EXPECT_FALSE(RoundTrip(dir, "g.json", ToJsonText(r)).fit.intervals.has_value());
  std::string text = ToJsonText(r);
  text.insert(text.rfind('}'), ", \"intervals\": {\"bounds\": {\"gamma\": [1.0]}}");
  try {
    RoundTrip(dir, "bad.json", text);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("intervals.bounds.gamma: expected [lower, upper]"), std::string::npos)
        << e.what();
  }
}

TEST(ResultsJson, RingEquilibriumRoundTrip) {
  TempDir dir;
  RingEquilibriumResult r;
  r.command = "maglev equilibrium --model m.toml --V-rms 20 120 --json e.json";
  r.model = InputFile(dir);
  r.inputs = {r.model};
  RingEquilibrium low;  // cannot lift: no heights, notes say why
  low.V_rms = 20.0;
  low.weight = 0.52;
  low.perturbation_note = "cannot lift the ring";
  low.periodic_note = "cannot lift the ring (exact)";
  low.i1_rms = 0.5;
  low.i2_rms = 120.0;
  low.i1_rms_exact = 0.51;
  low.i2_rms_exact = 121.0;
  low.mean_force = 0.01;
  low.mean_force_exact = 0.011;
  RingEquilibrium high = low;
  high.V_rms = 120.0;
  high.z0_perturbation = 0.031;
  high.z0_periodic = 0.0305;
  high.perturbation_note = high.periodic_note = "";
  high.ripple_amplitude = 2.5e-6;
  r.equilibria = {low, high};

  const ResultsDocument doc = RoundTrip(dir, "eq.json", ToJsonText(r));
  ASSERT_EQ(doc.kind, ResultKind::kRingEquilibrium);
  const RingEquilibriumResult& b = doc.ring_equilibrium;
  EXPECT_EQ(b.command, r.command);
  EXPECT_EQ(b.model, r.model);
  EXPECT_EQ(b.inputs, r.inputs);
  ASSERT_EQ(b.equilibria.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const RingEquilibrium &x = r.equilibria[k], &y = b.equilibria[k];
    EXPECT_DOUBLE_EQ(y.V_rms, x.V_rms);
    EXPECT_DOUBLE_EQ(y.weight, x.weight);
    EXPECT_EQ(y.z0_perturbation, x.z0_perturbation);
    EXPECT_EQ(y.z0_periodic, x.z0_periodic);
    EXPECT_EQ(y.perturbation_note, x.perturbation_note);
    EXPECT_EQ(y.periodic_note, x.periodic_note);
    EXPECT_DOUBLE_EQ(y.i1_rms, x.i1_rms);
    EXPECT_DOUBLE_EQ(y.i2_rms, x.i2_rms);
    EXPECT_DOUBLE_EQ(y.i1_rms_exact, x.i1_rms_exact);
    EXPECT_DOUBLE_EQ(y.i2_rms_exact, x.i2_rms_exact);
    EXPECT_DOUBLE_EQ(y.mean_force, x.mean_force);
    EXPECT_DOUBLE_EQ(y.mean_force_exact, x.mean_force_exact);
    EXPECT_DOUBLE_EQ(y.ripple_amplitude, x.ripple_amplitude);
  }
  EXPECT_EQ(ToJsonText(b), ToJsonText(r));
}

TEST(ResultsJson, TunedLcStaticRoundTrip) {
  TempDir dir;
  TunedLcStaticResult r;
  r.command = "maglev equilibrium --model lc.toml --json s.json";
  r.model = InputFile(dir);
  r.inputs = {r.model};
  r.state = {2513.27, 0.0192, -5.75, 5000.0, -9.1, 1.2, -0.7, 2.77, 1.6e-3, 0.0};
  const ResultsDocument doc = RoundTrip(dir, "s.json", ToJsonText(r));
  ASSERT_EQ(doc.kind, ResultKind::kLcStatic);
  EXPECT_EQ(doc.lc_static.command, r.command);
  EXPECT_EQ(doc.lc_static.model, r.model);
  for (const StaticStateMember& m : StaticStateMembers())
    EXPECT_DOUBLE_EQ(doc.lc_static.state.*m.field, r.state.*m.field) << m.name;
  EXPECT_EQ(ToJsonText(doc.lc_static), ToJsonText(r));
}

TEST(ResultsJson, RootsRoundTrip) {
  TempDir dir;
  RootsResult r;
  r.command = "maglev roots --model lc.toml --Kp 0.94 --T 0.01 --n 5 --sign -1 --json";
  r.model = InputFile(dir);
  r.inputs = {r.model};
  r.gains = TunedLcGains{0.94, 0.01, 5, -1};
  r.modes = SampleModes(0.01);
  ResultsDocument doc = RoundTrip(dir, "r.json", ToJsonText(r));
  ASSERT_EQ(doc.kind, ResultKind::kRoots);
  EXPECT_EQ(doc.roots.command, r.command);
  ASSERT_TRUE(doc.roots.gains.has_value());
  ExpectGainsEqual(*doc.roots.gains, *r.gains);
  ExpectModesEqual(doc.roots.modes, r.modes);
  EXPECT_EQ(ToJsonText(doc.roots), ToJsonText(r));
  // Uncontrolled: no gains, no spurious root, no dominant pair.
  r.gains.reset();
  r.modes.spurious_roots.clear();
  r.modes.roots = r.modes.true_roots = {{-120.0, 0.0}};
  r.modes.dominant_pair.reset();
  r.modes.min_slow_damping = 1.0;
  doc = RoundTrip(dir, "u.json", ToJsonText(r));
  ASSERT_EQ(doc.kind, ResultKind::kRoots);
  EXPECT_FALSE(doc.roots.gains.has_value());
  ExpectModesEqual(doc.roots.modes, r.modes);
}

TEST(ResultsJson, DesignRoundTrip) {
  TempDir dir;
  DesignResult r;
  r.command = "maglev design --model lc.toml --sign both --seed 3 --verify --json d.json";
  r.model = InputFile(dir);
  r.inputs = {r.model};
  r.seed = 3;
  for (int sign : {-1, 1}) {
    SignDesign d;
    d.sign = sign;
    d.feasible = sign > 0;
    d.gains = {4.5 + sign, 0.02, 7, sign};
    d.spectral_abscissa = sign > 0 ? -2.5 : 0.2;
    d.min_slow_damping = sign > 0 ? 0.03 : -0.002;
    d.modes = SampleModes(0.02);
    d.evaluations = 1234;
    r.search.by_sign.push_back(d);
  }
  r.search.best = 1;
  r.search.seconds = 2.25;
  r.search.parameter_sets = 3;
  r.nominal_gains = {0.94, 0.01, 5, -1};
  r.nominal_modes = SampleModes(0.01);
  r.robust_from = RobustDraws{"identify.json", 2, {"R", "m"}, {{16.9, 1.11}, {17.2, 1.13}}};
  Verification v;
  v.predicted_rate = -2.5;
  v.predicted_omega = 2.0 * M_PI * 12.5;
  v.spectral_abscissa = -2.5;
  v.measured = {true, -2.45, 2.0 * M_PI * 12.4, 0.003};
  v.duration = 0.4;
  v.decays = true;
  r.verify = v;

  const ResultsDocument doc = RoundTrip(dir, "d.json", ToJsonText(r));
  ASSERT_EQ(doc.kind, ResultKind::kDesign);
  const DesignResult& b = doc.design;
  EXPECT_EQ(b.command, r.command);
  EXPECT_EQ(b.model, r.model);
  EXPECT_EQ(b.inputs, r.inputs);
  EXPECT_EQ(b.seed, r.seed);
  ASSERT_EQ(b.search.by_sign.size(), 2u);
  EXPECT_EQ(b.search.best, r.search.best);
  EXPECT_DOUBLE_EQ(b.search.seconds, r.search.seconds);
  EXPECT_EQ(b.search.parameter_sets, r.search.parameter_sets);
  for (size_t k = 0; k < 2; ++k) {
    const SignDesign &x = r.search.by_sign[k], &y = b.search.by_sign[k];
    EXPECT_EQ(y.sign, x.sign);
    EXPECT_EQ(y.feasible, x.feasible);
    ExpectGainsEqual(y.gains, x.gains);
    EXPECT_DOUBLE_EQ(y.spectral_abscissa, x.spectral_abscissa);
    EXPECT_DOUBLE_EQ(y.min_slow_damping, x.min_slow_damping);
    ExpectModesEqual(y.modes, x.modes);
    EXPECT_EQ(y.evaluations, x.evaluations);
  }
  ExpectGainsEqual(b.nominal_gains, r.nominal_gains);
  ExpectModesEqual(b.nominal_modes, r.nominal_modes);
  ASSERT_TRUE(b.robust_from.has_value());
  EXPECT_EQ(b.robust_from->results, r.robust_from->results);
  EXPECT_EQ(b.robust_from->samples, r.robust_from->samples);
  EXPECT_EQ(b.robust_from->names, r.robust_from->names);
  EXPECT_EQ(b.robust_from->sets, r.robust_from->sets);
  ASSERT_TRUE(b.verify.has_value());
  EXPECT_DOUBLE_EQ(b.verify->predicted_rate, v.predicted_rate);
  EXPECT_DOUBLE_EQ(b.verify->predicted_omega, v.predicted_omega);
  EXPECT_DOUBLE_EQ(b.verify->spectral_abscissa, v.spectral_abscissa);
  EXPECT_EQ(b.verify->measured.oscillatory, v.measured.oscillatory);
  EXPECT_DOUBLE_EQ(b.verify->measured.rate, v.measured.rate);
  EXPECT_DOUBLE_EQ(b.verify->measured.omega, v.measured.omega);
  EXPECT_DOUBLE_EQ(b.verify->measured.fit_rms, v.measured.fit_rms);
  EXPECT_DOUBLE_EQ(b.verify->duration, v.duration);
  EXPECT_EQ(b.verify->decays, v.decays);
}

void ExpectBallGainsEqual(const BallGains& a, const BallGains& b) {
  EXPECT_DOUBLE_EQ(a.Kp, b.Kp);
  EXPECT_DOUBLE_EQ(a.Ki, b.Ki);
  EXPECT_DOUBLE_EQ(a.Kd, b.Kd);
  EXPECT_DOUBLE_EQ(a.Tf, b.Tf);
  EXPECT_DOUBLE_EQ(a.Tr, b.Tr);
}

// Equal, an infinity as the same infinity and NaN as NaN.
void ExpectSame(double a, double b, const std::string& what) {
  if (std::isnan(b)) EXPECT_TRUE(std::isnan(a)) << what;
  else EXPECT_EQ(a, b) << what;
}

void ExpectMarginsEqual(const LoopMargins& a, const LoopMargins& b) {
  EXPECT_EQ(a.problem, b.problem);
  EXPECT_EQ(a.break_point, b.break_point);
  EXPECT_EQ(a.noise_unit, b.noise_unit);
  ExpectSame(a.max_rad_s, b.max_rad_s, "max_rad_s");
  if (!b.problem.empty()) return;
  for (const auto& [x, y, what] : std::vector<std::tuple<double, double, const char*>>{
           {a.gain_margin_db, b.gain_margin_db, "gm"}, {a.gain_margin_up_db, b.gain_margin_up_db, "gm up"},
           {a.gain_margin_down_db, b.gain_margin_down_db, "gm down"},
           {a.gain_margin_up_rad_s, b.gain_margin_up_rad_s, "gm up at"},
           {a.gain_margin_down_rad_s, b.gain_margin_down_rad_s, "gm down at"},
           {a.phase_margin_deg, b.phase_margin_deg, "pm"}, {a.crossover_rad_s, b.crossover_rad_s, "wc"},
           {a.delay_margin_s, b.delay_margin_s, "dm"}, {a.delay_margin_samples, b.delay_margin_samples, "dm samples"},
           {a.delay_crossover_rad_s, b.delay_crossover_rad_s, "dm at"}, {a.Ms, b.Ms, "Ms"},
           {a.Ms_rad_s, b.Ms_rad_s, "Ms at"}, {a.noise_peak, b.noise_peak, "noise"},
           {a.noise_peak_rad_s, b.noise_peak_rad_s, "noise at"}, {a.noise_rms, b.noise_rms, "rms"}})
    ExpectSame(x, y, what);
}

void ExpectGoalChecksEqual(const std::vector<GoalCheck>& a, const std::vector<GoalCheck>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].name, b[k].name);
    EXPECT_EQ(a[k].unit, b[k].unit);
    EXPECT_EQ(a[k].sense, b[k].sense);
    ExpectSame(a[k].bound, b[k].bound, a[k].name + " bound");
    ExpectSame(a[k].predicted, b[k].predicted, a[k].name + " predicted");
    ExpectSame(a[k].measured, b[k].measured, a[k].name + " measured");
    EXPECT_EQ(a[k].passes, b[k].passes);
  }
}

LoopMargins SampleMargins(double scale) {
  LoopMargins m;
  m.problem = "";
  m.break_point = "plant input";
  m.noise_unit = "V/V";
  m.max_rad_s = 3141.5;
  m.gain_margin_up_db = 11.25 * scale, m.gain_margin_down_db = 6.5 * scale;
  m.gain_margin_db = 6.5 * scale;
  m.gain_margin_up_rad_s = 410.0, m.gain_margin_down_rad_s = 45.5;
  m.phase_margin_deg = 31.25 * scale, m.crossover_rad_s = 125.5;
  m.delay_margin_s = HUGE_VAL;  // no crossover lag: "inf" in the file
  m.delay_margin_samples = HUGE_VAL;
  m.Ms = 1.875 * scale, m.Ms_rad_s = 150.25;
  m.noise_peak = 16.5, m.noise_peak_rad_s = 3141.5, m.noise_rms = 14.75;
  return m;
}

void ExpectBallPolesEqual(const BallPoleSummary& a, const BallPoleSummary& b) {
  EXPECT_DOUBLE_EQ(a.spectral_radius, b.spectral_radius);
  EXPECT_DOUBLE_EQ(a.min_damping, b.min_damping);
  EXPECT_DOUBLE_EQ(a.dominant_abs_s, b.dominant_abs_s);
  ExpectRootsEqual({a.dominant}, {b.dominant});
  ExpectRootsEqual(a.poles, b.poles);
  EXPECT_EQ(a.problem, b.problem);
}

void ExpectBallStepEqual(const BallStepCheck& a, const BallStepCheck& b) {
  EXPECT_DOUBLE_EQ(a.r_from, b.r_from);
  EXPECT_DOUBLE_EQ(a.r_to, b.r_to);
  EXPECT_DOUBLE_EQ(a.t_step, b.t_step);
  EXPECT_DOUBLE_EQ(a.window, b.window);
  EXPECT_DOUBLE_EQ(a.u_min, b.u_min);
  EXPECT_DOUBLE_EQ(a.u_max, b.u_max);
  EXPECT_DOUBLE_EQ(a.peak_drive, b.peak_drive);
  EXPECT_EQ(a.within_limits, b.within_limits);
  ExpectSame(a.overshoot, b.overshoot, "overshoot");
  ExpectSame(a.settling_time, b.settling_time, "settling");
  ExpectSame(a.predicted.overshoot, b.predicted.overshoot, "predicted overshoot");
  ExpectSame(a.predicted.settling_time, b.predicted.settling_time, "predicted settling");
  ExpectSame(a.predicted.u_min, b.predicted.u_min, "predicted u_min");
  ExpectSame(a.predicted.u_max, b.predicted.u_max, "predicted u_max");
  ExpectSame(a.predicted.peak_drive, b.predicted.peak_drive, "predicted peak");
  EXPECT_EQ(a.problem, b.problem);
}

// A ball design with every field set to a distinct value (the magnitudes of the Quanser rig's
// design in docs/ball_levitator_design.md; the values themselves only have to survive the trip).
BallDesignResult SampleBallDesign(const TempDir& dir) {
  BallDesignResult r;
  r.command = "maglev design --model ball.toml --seed 4 --verify --json bd.json";
  r.model = dir.File("ball.toml", "system = \"ball_levitator\"\n");
  r.inputs = {r.model};
  r.seed = 4;
  r.goals.max_overshoot = 0.4;
  r.goals.max_Ms = 1.9;
  r.goals.min_gain_margin_db = 5.5;
  r.goals.min_phase_margin_deg = 35.0;
  r.goals.max_noise_gain = 20.5;
  r.goals.min_damping = 0.3;
  r.goals.bandwidth_fraction = 0.25;
  r.origin_radius = 0.05;
  r.bandwidth_limit = 157.08;
  r.overshoot_target = 0.375;
  r.tightenings = 2;
  r.worst_overshoot = 0.21;
  r.predicted_overshoot = 0.205;
  r.model_margins = SampleMargins(1.0);
  r.margins = SampleMargins(1.25);
  r.worst_margins = SampleMargins(1.5);
  r.checks = {{"overshoot", "", "max", 0.4, 0.205, 0.21, true},
              {"settling_time", "s", "", NAN, 0.125, 0.25, true},
              {"gain_margin", "dB", "min", 5.5, HUGE_VAL, NAN, true}};
  r.operating_gap = 0.008;
  r.Ts = 0.002;
  r.model_gains = {-300.0, -1500.0, -9.0, 0.004, 0.0};
  r.gains = {-412.5, -2210.25, -11.75, 0.004, 0.0125};
  r.model_poles.spectral_radius = 0.991;
  r.model_poles.min_damping = 0.12;
  r.model_poles.dominant_abs_s = 41.5;
  r.model_poles.dominant = {0.98, 0.14};
  r.model_poles.poles = {{0.98, 0.14}, {0.98, -0.14}, {0.5, 0.0}};
  r.model_poles.problem = "";
  r.poles.spectral_radius = 0.962;
  r.poles.min_damping = 0.31;
  r.poles.dominant_abs_s = 30.25;
  r.poles.dominant = {0.95, 0.15};
  r.poles.poles = {{0.95, 0.15}, {0.95, -0.15}, {0.2, 0.0}, {-0.01, 0.0}};
  r.poles.problem = "";
  r.worst_radius = 0.971;
  r.worst_damping = 0.305;
  r.model_worst_radius = 0.995;
  BallStepCheck k;
  k.r_from = 0.008;
  k.r_to = 0.009;
  k.t_step = 1.0;
  k.window = 1.5;
  k.u_min = -2.5;
  k.u_max = 7.25;
  k.peak_drive = 1.8;
  k.within_limits = true;
  k.overshoot = 0.21;
  k.settling_time = 0.3125;
  k.predicted = {0.205, 0.3, -2.25, 7.0, 1.75};
  k.problem = "";
  r.steps = {k, k};
  r.steps[1].r_from = 0.009;
  r.steps[1].r_to = 0.008;
  r.steps[1].within_limits = false;
  r.steps[1].problem = "the ball left its travel at t = 1.2 s";
  BallVerification v;
  v.step = k;
  v.steps = {k, r.steps[1]};
  v.measured_margins = SampleMargins(1.125);
  v.checks = r.checks;
  v.checks[2].measured = 6.25;
  v.overshoot = 0.19;
  v.settling_time = 0.31;
  v.measured_decay = 0.9603;
  v.predicted_decay = 0.9615;
  v.fit_samples = 120;
  v.decay_tolerance = 0.01;
  v.passes = true;
  r.verify = v;
  r.parameter_sets = 3;
  r.robust_from = "identify.json";
  r.robust_names = {"k_m", "m"};  // alphabetical: the JSON object's key order
  r.robust_sets = {{6.5e-5, 0.068}, {6.6e-5, 0.069}};
  r.evaluations = 812;
  r.seconds = 3.5;
  r.feasible = true;
  r.failure = "";
  return r;
}

TEST(ResultsJson, BallDesignRoundTrip) {
  // Every field ToJsonText(const BallDesignResult&) writes reads back as written; `feasible`
  // (not written) follows from the status.
  TempDir dir;
  const BallDesignResult r = SampleBallDesign(dir);
  const ResultsDocument doc = RoundTrip(dir, "bd.json", ToJsonText(r));
  ASSERT_EQ(doc.kind, ResultKind::kBallDesign);
  EXPECT_STREQ(KindName(doc.kind), "ball_design");
  const BallDesignResult& b = doc.ball_design;
  EXPECT_EQ(b.command, r.command);
  EXPECT_EQ(b.model, r.model);
  EXPECT_EQ(b.inputs, r.inputs);
  EXPECT_EQ(b.seed, r.seed);
  EXPECT_DOUBLE_EQ(b.goals.max_overshoot, r.goals.max_overshoot);
  EXPECT_DOUBLE_EQ(b.goals.max_Ms, r.goals.max_Ms);
  EXPECT_DOUBLE_EQ(b.goals.min_gain_margin_db, r.goals.min_gain_margin_db);
  EXPECT_DOUBLE_EQ(b.goals.min_phase_margin_deg, r.goals.min_phase_margin_deg);
  EXPECT_DOUBLE_EQ(b.goals.max_noise_gain, r.goals.max_noise_gain);
  EXPECT_DOUBLE_EQ(b.goals.min_damping, r.goals.min_damping);
  EXPECT_DOUBLE_EQ(b.goals.bandwidth_fraction, r.goals.bandwidth_fraction);
  EXPECT_DOUBLE_EQ(b.origin_radius, r.origin_radius);
  EXPECT_DOUBLE_EQ(b.bandwidth_limit, r.bandwidth_limit);
  EXPECT_DOUBLE_EQ(b.overshoot_target, r.overshoot_target);
  EXPECT_EQ(b.tightenings, r.tightenings);
  EXPECT_DOUBLE_EQ(b.worst_overshoot, r.worst_overshoot);
  EXPECT_DOUBLE_EQ(b.predicted_overshoot, r.predicted_overshoot);
  ExpectMarginsEqual(b.model_margins, r.model_margins);
  ExpectMarginsEqual(b.margins, r.margins);
  ExpectMarginsEqual(b.worst_margins, r.worst_margins);
  ExpectGoalChecksEqual(b.checks, r.checks);
  EXPECT_DOUBLE_EQ(b.operating_gap, r.operating_gap);
  EXPECT_DOUBLE_EQ(b.Ts, r.Ts);
  ExpectBallGainsEqual(b.model_gains, r.model_gains);
  ExpectBallGainsEqual(b.gains, r.gains);
  ExpectBallPolesEqual(b.model_poles, r.model_poles);
  ExpectBallPolesEqual(b.poles, r.poles);
  EXPECT_DOUBLE_EQ(b.worst_radius, r.worst_radius);
  EXPECT_DOUBLE_EQ(b.worst_damping, r.worst_damping);
  EXPECT_DOUBLE_EQ(b.model_worst_radius, r.model_worst_radius);
  ASSERT_EQ(b.steps.size(), r.steps.size());
  for (size_t k = 0; k < r.steps.size(); ++k) ExpectBallStepEqual(b.steps[k], r.steps[k]);
  ASSERT_TRUE(b.verify.has_value());
  ExpectBallStepEqual(b.verify->step, r.verify->step);
  ASSERT_EQ(b.verify->steps.size(), r.verify->steps.size());
  for (size_t k = 0; k < r.verify->steps.size(); ++k) ExpectBallStepEqual(b.verify->steps[k], r.verify->steps[k]);
  ExpectMarginsEqual(b.verify->measured_margins, r.verify->measured_margins);
  ExpectGoalChecksEqual(b.verify->checks, r.verify->checks);
  EXPECT_DOUBLE_EQ(b.verify->overshoot, r.verify->overshoot);
  EXPECT_DOUBLE_EQ(b.verify->settling_time, r.verify->settling_time);
  EXPECT_DOUBLE_EQ(b.verify->measured_decay, r.verify->measured_decay);
  EXPECT_DOUBLE_EQ(b.verify->predicted_decay, r.verify->predicted_decay);
  EXPECT_EQ(b.verify->fit_samples, r.verify->fit_samples);
  EXPECT_DOUBLE_EQ(b.verify->decay_tolerance, r.verify->decay_tolerance);
  EXPECT_EQ(b.verify->passes, r.verify->passes);
  EXPECT_EQ(b.parameter_sets, r.parameter_sets);
  EXPECT_EQ(b.robust_from, r.robust_from);
  EXPECT_EQ(b.robust_names, r.robust_names);
  EXPECT_EQ(b.robust_sets, r.robust_sets);
  EXPECT_EQ(b.evaluations, r.evaluations);
  EXPECT_DOUBLE_EQ(b.seconds, r.seconds);
  EXPECT_EQ(b.feasible, r.feasible);
  EXPECT_EQ(b.failure, r.failure);
}

TEST(ResultsJson, FailedBallDesignRoundTrip) {
  // A failed design without --verify, without a noise or bandwidth goal, unstable: the
  // infinities are written as "inf" and read back as HUGE_VAL (the struct's "none"), the failure and the
  // problems of an unlinearisable loop survive, and it is infeasible.
  TempDir dir;
  BallDesignResult r = SampleBallDesign(dir);
  r.goals.max_noise_gain = HUGE_VAL;
  r.goals.bandwidth_fraction = HUGE_VAL;
  r.worst_overshoot = HUGE_VAL;
  r.margins.problem = "the closed loop is unstable: no margins";
  r.verify.reset();
  r.robust_from.clear();
  r.robust_names.clear();
  r.robust_sets.clear();
  r.model_poles.problem = "no equilibrium at the operating gap";
  r.feasible = false;
  r.failure = "no gains within the bounds stabilise the loop (best worst spectral radius 1.02)";
  const BallDesignResult b = RoundTrip(dir, "bf.json", ToJsonText(r)).ball_design;
  EXPECT_EQ(b.goals.max_noise_gain, HUGE_VAL);
  EXPECT_EQ(b.goals.bandwidth_fraction, HUGE_VAL);
  EXPECT_EQ(b.worst_overshoot, HUGE_VAL);
  EXPECT_EQ(b.margins.problem, r.margins.problem);
  EXPECT_FALSE(b.verify.has_value());
  EXPECT_TRUE(b.robust_from.empty());
  EXPECT_EQ(b.model_poles.problem, r.model_poles.problem);
  EXPECT_FALSE(b.feasible);
  EXPECT_EQ(b.failure, r.failure);
}

TEST(ResultsJson, PlanRoundTrip) {
  // Every field of a plan result, with a not-determined parameter (null sd, -inf D written as
  // null), an open profile side and a search block, reads back as written.
  TempDir dir;
  PlanResult r;
  r.command = "maglev plan --model model.toml --search s.toml";
  r.model = "model.toml";
  r.inputs = {InputFile(dir)};
  r.free = {"R1", "R2"};
  r.verify = 5;
  r.seed = 7;
  PlannedCandidate a;
  a.name = "today";
  a.description = "2 traces";
  a.d_score = -HUGE_VAL;
  a.a_score = HUGE_VAL;
  a.e_score = 0.0;
  a.parameters = {{"R1", "Ohm", 10.6, 0.002, 0.0021, std::nullopt},
                  {"R2", "Ohm", 6.45e-5, std::nullopt, std::nullopt,
                   PredictedInterval{std::nullopt, 1.3e-4, "bound", "threshold"}}};
  a.correlation = {{1.0, std::nullopt}, {std::nullopt, 1.0}};
  a.replicates = 5;
  a.failed = 1;
  PlannedCandidate b = a;
  b.name = "with i2";
  b.d_score = 52.5;
  b.a_score = 0.05;
  b.e_score = 19.7;
  b.parameters[1].std_error = 1.45e-5;
  b.parameters[1].profile.reset();
  b.correlation = {{1.0, -0.31}, {-0.31, 1.0}};
  r.candidates = {a, b};
  r.search = PlanSearch{"A", "NLopt", 120, 4, 1, 16.7, 0.25, "[[candidate]]\n"};
  const ResultsDocument doc = RoundTrip(dir, "plan.json", ToJsonText(r));
  ASSERT_EQ(doc.kind, ResultKind::kPlan);
  EXPECT_STREQ(KindName(doc.kind), "plan");
  const PlanResult& q = doc.plan;
  EXPECT_EQ(q.command, r.command);
  EXPECT_EQ(q.free, r.free);
  EXPECT_EQ(q.verify, 5);
  EXPECT_EQ(q.seed, 7u);
  ASSERT_EQ(q.candidates.size(), 2u);
  EXPECT_EQ(q.candidates[0].d_score, -HUGE_VAL);
  EXPECT_EQ(q.candidates[0].a_score, HUGE_VAL);
  EXPECT_EQ(q.candidates[0].failed, 1);
  EXPECT_DOUBLE_EQ(*q.candidates[0].parameters[0].std_error, 0.002);
  EXPECT_DOUBLE_EQ(*q.candidates[0].parameters[0].achieved, 0.0021);
  EXPECT_FALSE(q.candidates[0].parameters[1].std_error);
  ASSERT_TRUE(q.candidates[0].parameters[1].profile);
  EXPECT_FALSE(q.candidates[0].parameters[1].profile->lower);
  EXPECT_DOUBLE_EQ(*q.candidates[0].parameters[1].profile->upper, 1.3e-4);
  EXPECT_EQ(q.candidates[0].parameters[1].profile->lower_termination, "bound");
  EXPECT_FALSE(q.candidates[0].correlation[0][1]);
  EXPECT_DOUBLE_EQ(*q.candidates[1].correlation[0][1], -0.31);
  EXPECT_DOUBLE_EQ(*q.candidates[1].parameters[1].std_error, 1.45e-5);
  ASSERT_TRUE(q.search);
  EXPECT_EQ(q.search->criterion, "A");
  EXPECT_EQ(q.search->chosen, 1u);
  EXPECT_EQ(q.search->evaluations, 120);
  EXPECT_DOUBLE_EQ(q.search->peak_height, 0.25);
  EXPECT_TRUE(std::isnan(q.search->min_gap));  // a ring plan has no gap range
  // A tuned-LC search: its gap range round-trips, its height is null.
  r.search->peak_height = NAN;
  r.search->min_gap = 1.315e-3;
  r.search->max_gap = 1.489e-3;
  const PlanResult lc = RoundTrip(dir, "plan_lc.json", ToJsonText(r)).plan;
  EXPECT_TRUE(std::isnan(lc.search->peak_height));
  EXPECT_DOUBLE_EQ(lc.search->min_gap, 1.315e-3);
  EXPECT_DOUBLE_EQ(lc.search->max_gap, 1.489e-3);
  EXPECT_EQ(q.Best("D"), 1u);
  EXPECT_EQ(q.Best("A"), 1u);
  EXPECT_EQ(q.Best("E"), 1u);
}

TEST(ResultsJson, BaselineRoundTrip) {
  TempDir dir;
  Baseline base;
  base.results = {{"identify.json", "identify", "maglev identify --model m.toml", "0123456789abcdef"}};
  base.quantities = {{"identify:R1", 10.2, "Ohm"}, {"identify:beta.std_error", std::nullopt, "kg/s"},
                     {"identify:converged", 1.0, "bool"}};
  const std::string path = dir.File("base.json", ToJsonText(base));
  const Baseline b = ReadBaseline(path);
  EXPECT_EQ(b.file, path);
  ASSERT_EQ(b.results.size(), 1u);
  EXPECT_EQ(b.results[0].file, "identify.json");
  EXPECT_EQ(b.results[0].kind, "identify");
  EXPECT_EQ(b.results[0].command, base.results[0].command);
  EXPECT_EQ(b.results[0].fnv1a64, base.results[0].fnv1a64);
  ASSERT_EQ(b.quantities.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(b.quantities[k].key, base.quantities[k].key);
    EXPECT_EQ(b.quantities[k].value, base.quantities[k].value);
    EXPECT_EQ(b.quantities[k].unit, base.quantities[k].unit);
  }
}

// InputError whose message contains every one of `parts`.
void ExpectInputError(const std::string& path, const std::vector<std::string>& parts) {
  try {
    ReadResults(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(ResultsJson, BadValuesNameTheFileAndTheKey) {
  TempDir dir;
  const std::string head = "{\"command\": \"maglev identify --model m.toml\", \"parameters\": {\"R1\": {\"value\": ";
  ExpectInputError(dir.File("s.json", head + "\"10.2\"}}}"),
                   {dir.path() + "/s.json", "parameters.R1.value", "expected a number, got string"});
  ExpectInputError(dir.File("n.json", head + "null}}}"), {dir.path() + "/n.json", "parameters.R1.value", "null"});
  ExpectInputError(dir.File("m.json", "{\"command\": \"maglev identify\", \"parameters\": {\"R1\": {}}}"),
                   {"parameters.R1.value: missing"});
  ExpectInputError(dir.File("c.json", head + "1.0}}, \"correlation\": {\"parameters\": [\"R1\"], \"matrix\": []}}"),
                   {"correlation.matrix", "expected 1 rows"});
  ExpectInputError(dir.File("x.json", "{\"command\": \"maglev fit semi-empirical\", \"parameters\": "
                                      "{\"gamma\": {\"value\": 500}}}"),
                   {"parameters.delta: missing"});
  ExpectInputError(dir.File("e.json", "{\"equilibria\": [{\"V_rms\": 120, \"weight\": true}]}"),
                   {"equilibria[0].weight", "expected a number, got boolean"});
  ExpectInputError(dir.File("u.json", "{\"hello\": 1}"), {dir.path() + "/u.json", "unknown result kind"});
  ExpectInputError(dir.File("j.json", "{\"parameters\": "), {"not valid JSON"});
  ExpectInputError(dir.path() + "/missing.json", {dir.path() + "/missing.json", "cannot be read"});
}

TEST(ResultsJson, BallDesignBadValuesNameTheKey) {
  // Wrong types in a ball design file are InputErrors naming the key, as for the other kinds.
  TempDir dir;
  std::string text = ToJsonText(SampleBallDesign(dir));
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  ExpectInputError(dir.File("g.json", with("\"Kp\": -412.5", "\"Kp\": \"-412.5\"")),
                   {dir.path() + "/g.json", "gains.Kp", "expected a number, got string"});
  ExpectInputError(dir.File("p.json", with("\"passes\": true", "\"passes\": 1")),
                   {"checks[0].passes", "expected true or false"});
  ExpectInputError(dir.File("i.json", with("\"delay_margin_s\": \"inf\"", "\"delay_margin_s\": \"big\"")),
                   {"margins.delay_margin_s", "expected a number, \"inf\""});
  ExpectInputError(dir.File("z.json", with("\"poles_z\": [", "\"poles_z\": [3,")),
                   {"design_poles.poles_z[0]", "expected an array"});
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(ResultsJson, CommandsRecordEveryOptionThatChangesTheNumbers) {
  // The recorded command can be retyped to get the same numbers: options left at their
  // defaults (the model file's [design] bounds, seed 1) are written out as used.
  TempDir dir;
  const std::string lc = testing::SourcePath("datasets/tuned_lc/jin_higuchi1996.toml");
  const std::string design = dir.File("d.json");
  const auto d = testing::RunMaglev("design --model " + lc + " --Kp 0:10 --max-gain 30 --sign 1 --json " + design);
  ASSERT_EQ(d.status, 0) << d.output;
  const std::string command = ReadResults(design).command;
  for (const char* part : {" --Kp 0:10 ", " --T 0.0001:1 ", " --n 2:20 ", " --min-damping ", " --max-gain 30 ",
                           " --sign 1 ", " --seed 1"})
    EXPECT_TRUE(Contains(command, part)) << part << " not in " << command;
  const std::string roots = dir.File("r.json");
  ASSERT_EQ(std::system(("'" + std::string(MAGLEV_CLI) + "' roots --model " + lc + " --Kp 1.25 --json > " + roots).c_str()), 0);
  EXPECT_TRUE(Contains(ReadResults(roots).command, " --Kp 1.25 --T 0.01 --n 5 --sign -1")) << ReadResults(roots).command;
  const std::string trace = dir.File("t.csv");
  ASSERT_EQ(testing::RunMaglev("simulate --model " + testing::SourcePath("datasets/thomson_ring/maximov2020.toml") +
                               " --duration 0.01 --rtol 1e-9 --method bdf --out " + trace).status, 0);
  EXPECT_TRUE(Contains(testing::ReadFile(trace), " --duration 0.01 --rate 5000 --rtol 1e-09 --atol 1e-10 --method bdf"))
      << testing::ReadFile(trace).substr(0, 300);
}

}  // namespace
}  // namespace maglev
