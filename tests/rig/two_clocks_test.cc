// One experiment from two files, each on its own clock (docs/file_formats.md, "Several files of
// one experiment"): a DAQ file (t, u, i at 2 kHz) and a camera file (y at 200 fps) whose clock
// reads 0.3 s more, read as `daq.csv+camera.csv` with the clock offset `camera.clock` free (a
// delay of every channel of camera.csv, exact derivative −ẏ). Expectations: the same samples in
// one file on one clock (the merged file) fitted with the clock known; and the true offset.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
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
y_offset = 1e-3
)";
const char kStart[] = R"(system = "rl_spring"
[parameters]
R = 2.1
L0 = 0.01
x0 = 0.02
m = 0.05
k = 480.0
c = 0.55
y_offset = 1e-3
)";
constexpr double kOffset = 0.3;

bool HasWarning(const FitReport& r, const std::string& kind) {
  for (const IdentifiabilityWarning& w : r.identifiability)
    if (w.kind == kind) return true;
  return false;
}  // s: the camera's clock less the DAQ's

struct Files {
  std::string merged, daq, camera;
};

// The truth driven by a 2 V step with a 1.2 V, 7 Hz sine, 1 s at 2 kHz; seeded noise 2 mA on i
// and 2 µm on y; the camera's frames every 10th row up to 0.95 s (its clock: t + kOffset).
Files WriteFiles(const TempDir& dir, uint64_t seed) {
  std::unique_ptr<Rig> truth = LoadRig(dir.File("truth.toml", kTruth));
  TraceData trace;
  trace.file = "input";
  auto u = std::make_shared<Waveform>();
  for (int k = 0; k <= 2000; ++k) {
    trace.t.push_back(k / 2000.0);
    u->t.push_back(k / 2000.0);
    u->v.push_back(2.0 + 1.2 * std::sin(2.0 * M_PI * 7.0 * k / 2000.0));
  }
  u->FitCubicSpline();
  trace.input = u;
  std::vector<TraceData> traces = {trace};
  std::vector<std::string> notes;
  truth->Prepare(traces, 1e-10, &notes);
  const OutputRun run = truth->Simulate(traces[0], {}, traces[0].t, false);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> ni(0.0, 2e-3), ny(0.0, 2e-6);
  std::vector<std::vector<double>> merged(4), daq(3), camera(2);
  for (size_t k = 0; k < trace.t.size(); ++k) {
    const double t = trace.t[k], i = run.Value(k, 1) + ni(rng);
    const bool frame = k % 10 == 0 && t <= 0.95;
    const double y = frame ? run.Value(k, 2) + ny(rng) : NAN;
    merged[0].push_back(t), merged[1].push_back(run.Value(k, 0)), merged[2].push_back(i), merged[3].push_back(y);
    daq[0].push_back(t), daq[1].push_back(run.Value(k, 0)), daq[2].push_back(i);
    if (frame) camera[0].push_back(t + kOffset), camera[1].push_back(y);
  }
  Files f{dir.path() + "/merged.csv", dir.path() + "/daq.csv", dir.path() + "/camera.csv"};
  WriteCsv(f.merged, {"t", "u", "i", "y"}, merged);
  WriteCsv(f.daq, {"t", "u", "i"}, daq);
  WriteCsv(f.camera, {"t", "y"}, camera);
  return f;
}

TEST(TwoClocks, TheCameraClockIsFittedAndTheFitIsTheMergedFilesFit) {
  // Over 10 seeds: the two-file fit with camera.clock free (from 0.29 s) gives every parameter
  // within 0.1 σ̂ of the merged file's fit with the same freedom (the camera's delay y.delay
  // free: the same problem on one clock, delay = clock − 0.3 s), and its clock within 0.1 σ̂
  // of 0.3 s + that delay. The offset is within its σ̂ of 0.3 s in at least 4 of 10 (P = 0.99
  // for a calibrated σ̂: Binomial(10, 0.683)), within 2σ̂ in at least 8 (P = 0.988), within 4σ̂
  // in all. With the clock known (fixed at 0.3 s) the fit is the merged file's without a delay.
  TempDir dir;
  std::unique_ptr<Rig> rig = LoadRig(dir.File("start.toml", kStart));
  TraceIdentifyOptions o = DefaultIdentifyOptions(rig->Description());
  o.noise = {{"i", 2e-3}, {"y", 2e-6}};
  o.free = {"R", "k", "c"};
  TraceIdentifyOptions merged_delay = o, two = o;
  merged_delay.free.push_back("y.delay");
  two.free.push_back("camera.clock");
  two.sensors["camera.clock"] = 0.29;  // the start: a trigger log, to 10 ms
  TraceFormat format;
  format.clocks["camera"] = 0.29;
  int within1 = 0, within2 = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE(seed);
    const Files f = WriteFiles(dir, seed);
    const TraceData joined = ReadTrace(f.daq + "+" + f.camera, rig->Description(), format);
    ASSERT_EQ(joined.clocks.at("camera"), std::vector<std::string>{"y"});
    const FitReport b = IdentifyTraces(*rig, {joined}, two).report;
    const FitParameter& clock = b.Parameter("camera.clock");
    ASSERT_TRUE(clock.std_error) << b.Summary();
    EXPECT_EQ(clock.unit, "s");
    EXPECT_LT(std::fabs(clock.value - kOffset), 4.0 * *clock.std_error) << b.Summary();
    within1 += std::fabs(clock.value - kOffset) < *clock.std_error;
    within2 += std::fabs(clock.value - kOffset) < 2.0 * *clock.std_error;
    EXPECT_FALSE(HasWarning(b, "misfit")) << b.Summary();
    const FitReport a = IdentifyTraces(*rig, {ReadTrace(f.merged, rig->Description())}, merged_delay).report;
    for (const char* name : {"R", "k", "c"}) {
      const FitParameter &pa = a.Parameter(name), &pb = b.Parameter(name);
      ASSERT_TRUE(pa.std_error) << a.Summary();
      EXPECT_LT(std::fabs(pb.value - pa.value), 0.1 * *pa.std_error) << name << "\n" << a.Summary() << b.Summary();
    }
    EXPECT_LT(std::fabs(clock.value - kOffset - a.Parameter("y.delay").value), 0.1 * *clock.std_error);
    if (seed != 1) continue;
    // The clock known (--sensors camera.clock=0.3, fixed): the merged file's fit without a delay.
    const FitReport plain = IdentifyTraces(*rig, {ReadTrace(f.merged, rig->Description())}, o).report;
    TraceIdentifyOptions fixed = o;
    fixed.sensors["camera.clock"] = kOffset;
    TraceFormat known;
    known.clocks["camera"] = kOffset;
    const FitReport c = IdentifyTraces(*rig, {ReadTrace(f.daq + "+" + f.camera, rig->Description(), known)}, fixed).report;
    for (const char* name : {"R", "k", "c"})
      EXPECT_LT(std::fabs(c.Parameter(name).value - plain.Parameter(name).value), 0.01 * *plain.Parameter(name).std_error)
          << name;
    // A clock and a delay of one of its channels at once are refused.
    TraceIdentifyOptions both = two;
    both.free.push_back("y.delay");
    try {
      IdentifyTraces(*rig, {joined}, both);
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("both delay y"), std::string::npos) << e.what();
    }
  }
  std::cout << "camera.clock within 1 sigma in " << within1 << "/10 seeds, within 2 sigma in " << within2 << "/10\n";
  EXPECT_GE(within1, 4);
  EXPECT_GE(within2, 8);
}

}  // namespace
}  // namespace maglev::identify
