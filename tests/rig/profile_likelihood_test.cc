// Profile likelihoods (identify/profile_likelihood.h) through the engine on the RL spring–mass
// test rig (rl_spring_rig.cc): a linear case whose likelihood-ratio interval is known in closed
// form, a well-posed nonlinear case (smooth, monotone, close to the Wald interval), a flat
// direction (practically non-identifiable), a parameter on its bound (one-sided), and the
// bad --profile lists.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/errors.h"
#include "identify/trace_identification.h"
#include "io/csv.h"
#include "io/trace_reader.h"
#include "rig/registry.h"
#include "test_support.h"

namespace maglev::identify {
namespace {

using testing::TempDir;

const char kTruth[] = R"(system = "rl_spring"
[parameters]
R = 2.0
L0 = 0.01
x0 = 0.02
m = 0.05
k = 500.0
c = 0.5
y_offset = 0.0
)";
const double kSigmaI = 2e-3, kSigmaY = 2e-6;  // A, m
const double kSensorOffset = 1e-3;            // m: the position sensor reads this high

// A 2 V step with a 1.2 V, 7 Hz sine on top, sampled at 2 kHz for 1 s (as rig_engine_test.cc).
TraceData InputOnly() {
  TraceData trace;
  trace.file = "input";
  auto u = std::make_shared<Waveform>();
  for (int k = 0; k <= 2000; ++k) {
    const double t = k / 2000.0;
    trace.t.push_back(t);
    u->t.push_back(t);
    u->v.push_back(2.0 + 1.2 * std::sin(2.0 * M_PI * 7.0 * t));
  }
  u->FitCubicSpline();
  trace.input = u;
  return trace;
}

// The truth simulated at rtol 1e-10, the sensor offset added to y, seeded noise on i and y.
std::string WriteTrace(const std::string& model, const std::string& path) {
  std::unique_ptr<Rig> truth = LoadRig(model);
  std::vector<TraceData> input = {InputOnly()};
  std::vector<std::string> notes;
  truth->Prepare(input, 1e-10, &notes);
  std::vector<std::vector<double>> columns = SimulateTrace(*truth, input[0], {}).columns;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> ni(0.0, kSigmaI), ny(0.0, kSigmaY);
  for (double& v : columns[2]) v += ni(rng);
  for (double& v : columns[3]) v += kSensorOffset + ny(rng);
  WriteCsv(path, {"t", "u", "i", "y"}, columns);
  return path;
}

struct Fixture {
  TempDir dir;
  std::string model = dir.File("truth.toml", kTruth);
  std::string csv = WriteTrace(model, dir.File("trace.csv"));
};

Fixture& Data() {
  static Fixture f;
  return f;
}

TraceIdentifyResult Fit(const std::vector<std::string>& free, const std::vector<std::string>& profile,
                        const BoundsMap& bounds = {}, const std::string& model = Data().model) {
  std::unique_ptr<Rig> rig = LoadRig(model);
  TraceIdentifyOptions o = DefaultIdentifyOptions(rig->Description());
  o.free = free;
  o.bounds = bounds;
  o.noise = {{"i", kSigmaI}, {"y", kSigmaY}};
  o.profile.parameters = profile;
  return IdentifyTraces(*rig, {ReadTrace(Data().csv, rig->Description())}, o);
}

const ParameterProfile& Profile(const FitReport& r, const std::string& name) {
  for (const ParameterProfile& p : r.profiles.parameters)
    if (p.name == name) return p;
  throw std::out_of_range("no profile of " + name);
}

// Δ on each side of the optimum, outwards.
void ExpectMonotoneOutwards(const ParameterProfile& p) {
  size_t at = 0;
  while (at < p.points.size() && p.points[at].delta != 0.0) ++at;
  ASSERT_LT(at, p.points.size()) << p.name << ": the optimum is among the points";
  for (size_t k = at; k + 1 < p.points.size(); ++k)
    EXPECT_GT(p.points[k + 1].delta, p.points[k].delta) << p.name << " upper side, point " << k + 1;
  for (size_t k = at; k > 0; --k)
    EXPECT_GT(p.points[k - 1].delta, p.points[k].delta) << p.name << " lower side, point " << k - 1;
}

TEST(ProfileLikelihood, LinearOffsetGivesTheClosedFormInterval) {
  // With the rig's parameters fixed at the truth, y = y_model + o_y and i = i_model + o_i are
  // linear in the two sensor offsets and do not interact, so the profile of o_y is exactly
  //   Δ(o) = N_y (o − ô)² / σ_y²,  ô = mean(y − y_model),
  // and its 95 % likelihood-ratio interval with σ given is ô ± √χ²₁(0.95) σ_y/√N_y (√3.8415 =
  // 1.95996), the Wald interval. y_model is simulated here independently of the engine's fit.
  const TraceIdentifyResult r = Fit({"i.offset", "y.offset"}, {"y.offset"});
  const FitReport& rep = r.report;
  ASSERT_TRUE(rep.converged) << rep.Summary();
  std::unique_ptr<Rig> rig = LoadRig(Data().model);
  std::vector<TraceData> traces = {ReadTrace(Data().csv, rig->Description())};
  std::vector<std::string> notes;
  rig->Prepare(traces, rig->Description().rtol, &notes);
  const FittedTrace model = SimulateTrace(*rig, traces[0], {});
  const CsvTable data = ReadCsv(Data().csv);
  double mean = 0.0;
  for (size_t k = 0; k < data.rows(); ++k) mean += data.columns[3][k] - model.columns[3][k];
  const auto n = static_cast<double>(data.rows());
  mean /= n;
  const double half = 1.959963985 * kSigmaY / std::sqrt(n);

  EXPECT_DOUBLE_EQ(rep.profiles.threshold, 3.841458820694124);  // χ²₁(0.95), σ given
  EXPECT_EQ(rep.profiles.rule, "chi2(1)");
  const ParameterProfile& p = Profile(rep, "y.offset");
  EXPECT_EQ(p.verdict, "identifiable");
  EXPECT_NEAR(p.value, mean, 1e-3 * half);
  ASSERT_TRUE(p.lower.end && p.upper.end) << rep.Summary();
  // To 1e-3 of the half-width: the solver's tolerance on the optimum (the interpolation in √Δ
  // is exact for a parabola).
  EXPECT_NEAR(*p.lower.end, mean - half, 1e-3 * half);
  EXPECT_NEAR(*p.upper.end, mean + half, 1e-3 * half);
  // Every point on the closed-form parabola (the other offset re-optimised at each), to 1e-3
  // in Δ, and the Gaussian interval (σ̂ scaled by s² ≈ 1) within a few 1/√(2N) of it.
  ASSERT_GE(p.points.size(), 7u);
  for (const ProfilePoint& q : p.points)
    EXPECT_NEAR(q.delta, n * std::pow((q.value - mean) / kSigmaY, 2), 1e-3) << q.value;
  ExpectMonotoneOutwards(p);
  ASSERT_TRUE(p.gaussian_lower && p.gaussian_upper);
  EXPECT_NEAR(*p.gaussian_upper - mean, half, 0.05 * half);
}

TEST(ProfileLikelihood, WellPosedNonlinearProfilesAreSmoothAndNearTheWaldInterval) {
  // Five rig parameters and the sensor offset free. At this noise the model is nearly linear
  // over ±2σ (relative standard errors ~1e-3), so each likelihood-ratio interval is the Wald
  // interval θ̂ ± 1.96 σ_θ of the unscaled covariance (σ̂_θ / s) to well within 2 % of its
  // half-width; the profile rises monotonically on both sides.
  const TraceIdentifyResult r = Fit({"R", "L0", "x0", "k", "c", "y.offset"}, {"R", "k", "y.offset"});
  const FitReport& rep = r.report;
  ASSERT_TRUE(rep.converged) << rep.Summary();
  ASSERT_EQ(rep.profiles.parameters.size(), 3u);
  const double s = std::sqrt(rep.residual_variance);
  for (const ParameterProfile& p : rep.profiles.parameters) {
    EXPECT_EQ(p.verdict, "identifiable") << rep.Summary();
    ASSERT_TRUE(p.lower.end && p.upper.end && p.std_error) << rep.Summary();
    const double scale = p.log_coordinate ? p.value : 1.0;  // dp/dθ
    const double half = 1.959964 * *p.std_error / scale / s;  // in θ
    auto theta = [&](double v) { return p.log_coordinate ? std::log(v) : v; };
    EXPECT_NEAR(theta(*p.lower.end), theta(p.value) - half, 0.02 * half) << p.name;
    EXPECT_NEAR(theta(*p.upper.end), theta(p.value) + half, 0.02 * half) << p.name;
    ExpectMonotoneOutwards(p);
    EXPECT_EQ(p.resolved, 0) << p.name;  // no jump down on a well-posed profile
  }
  for (const IdentifiabilityWarning& w : rep.identifiability)
    EXPECT_NE(w.kind, "profile_better_optimum") << w.message;
}

TEST(ProfileLikelihood, AFlatDirectionIsPracticallyNonIdentifiable) {
  // The rig's y_offset and the sensor's y.offset both shift y by their value: only their sum is
  // determined. Holding y.offset anywhere in its box (± the largest |y|), y_offset (box ±0.01 m)
  // takes up the rest exactly, so the profile stays at Δ = 0 up to both bounds.
  const TraceIdentifyResult r = Fit({"y_offset", "y.offset"}, {"y.offset"}, {{"y_offset", {-0.01, 0.01}}});
  const FitReport& rep = r.report;
  const ParameterProfile& p = Profile(rep, "y.offset");
  EXPECT_EQ(p.verdict, "practically_non_identifiable") << rep.Summary();
  for (const ProfileSide* side : {&p.lower, &p.upper}) {
    EXPECT_EQ(side->termination, "bound") << side->message;
    EXPECT_FALSE(side->end.has_value());
    // Flat to the solver's tolerance (|Δcost| < 1e-6 cost ≈ 2e-3 at cost ≈ 2e3, i.e. 4e-3 in
    // Δ), and below the 0.05 the profile treats as noise: far below the threshold 3.84.
    EXPECT_LT(side->max_delta, 0.05);
  }
  bool warned = false;
  for (const IdentifiabilityWarning& w : rep.identifiability)
    warned |= w.kind == "practically_non_identifiable" && w.parameters == std::vector<std::string>{"y.offset"};
  EXPECT_TRUE(warned) << rep.Summary();
}

TEST(ProfileLikelihood, AParameterOnItsBoundGetsAOneSidedInterval) {
  // The rig's y_offset (linear, the rig's parameters fixed at the truth, i.offset free beside
  // it) boxed to [b, 2e-3] m with b = 1e-3 + 5e-8 above the sensor's true offset: if the mean
  // ô = mean(y − y_model) lies below b the fit ends on the lower bound, and the profile above
  // it is Δ(o) = N ((o − ô)² − (b − ô)²)/σ², crossing 3.8415 at ô + √((b − ô)² + 3.8415 σ²/N).
  std::string text = kTruth;
  text.replace(text.find("y_offset = 0.0"), 14, "y_offset = 1.5e-3");
  const std::string model = Data().dir.File("offset.toml", text);
  const double b = 1e-3 + 5e-8;
  const TraceIdentifyResult r = Fit({"y_offset", "i.offset"}, {"y_offset"}, {{"y_offset", {b, 2e-3}}}, model);
  const FitReport& rep = r.report;
  std::unique_ptr<Rig> rig = LoadRig(Data().model);
  std::vector<TraceData> traces = {ReadTrace(Data().csv, rig->Description())};
  std::vector<std::string> notes;
  rig->Prepare(traces, rig->Description().rtol, &notes);
  const FittedTrace sim = SimulateTrace(*rig, traces[0], {});
  const CsvTable data = ReadCsv(Data().csv);
  double mean = 0.0;
  for (size_t k = 0; k < data.rows(); ++k) mean += data.columns[3][k] - sim.columns[3][k];
  const auto n = static_cast<double>(data.rows());
  mean /= n;
  ASSERT_LT(mean, b) << "the seeded data put the optimum inside the box";
  ASSERT_EQ(rep.Parameter("y_offset").at_bound, "lower") << rep.Summary();
  const ParameterProfile& p = Profile(rep, "y_offset");
  EXPECT_EQ(p.verdict, "one_sided");
  EXPECT_EQ(p.lower.termination, "optimum_on_bound");
  EXPECT_FALSE(p.lower.end.has_value());
  ASSERT_TRUE(p.upper.end.has_value()) << rep.Summary();
  const double expected = mean + std::sqrt(std::pow(b - mean, 2) + 3.841458820694124 * kSigmaY * kSigmaY / n);
  // To 1e-3 of the interval's length above the bound (the solver's tolerance).
  EXPECT_NEAR(*p.upper.end, expected, 1e-3 * (expected - b));
  ExpectMonotoneOutwards(p);
}

TEST(ProfileLikelihood, BadListsNameTheParameter) {
  auto message = [](const std::vector<std::string>& profile) {
    try {
      Fit({"R", "y.offset"}, profile);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  EXPECT_NE(message({"Q"}).find("unknown parameter 'Q'"), std::string::npos) << message({"Q"});
  EXPECT_NE(message({"m"}).find("'m' is fixed"), std::string::npos) << message({"m"});
  EXPECT_NE(message({"i.gain"}).find("'i.gain' is fixed"), std::string::npos) << message({"i.gain"});
  EXPECT_NE(message({}).find("empty"), std::string::npos) << message({});
  EXPECT_NE(message({"R", "R"}).find("'R' is given twice"), std::string::npos);
}

}  // namespace
}  // namespace maglev::identify
