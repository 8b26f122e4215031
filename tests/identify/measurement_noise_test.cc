// The synthetic measurement of `maglev simulate --noise/--z-rate/--channels`, made row by row
// (MeasurementStream, which Measure also uses), against the whole-trace algorithm it replaced
// (written out here): every channel's noise drawn column by column from one generator, the
// camera frame k / z_rate given to the row nearest it (lower_bound, the row before on a
// nearer distance). Bit for bit equal, also for a dropped channel whose noise is still drawn.
#include "identify/measurement_noise.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/errors.h"

namespace maglev::identify {
namespace {

// The former Measure for a ring trace: columns t, then the kept channels.
std::vector<std::vector<double>> ColumnWise(const RingTrace& trace, const MeasurementOptions& o) {
  const std::vector<std::string> names = {"v", "i1", "i2", "z", "zdot"};
  const std::vector<const std::vector<double>*> data = {&trace.v, &trace.i1, &trace.i2, &trace.z, &trace.zdot};
  const std::vector<double>& t = trace.t;
  const size_t n = t.size();
  std::vector<uint8_t> frame(n, o.z_rate > 0.0 ? 0 : 1);
  if (o.z_rate > 0.0) {
    for (double tf = t.front(); tf <= t.back() + 1e-12; tf += 1.0 / o.z_rate) {
      size_t r = static_cast<size_t>(std::lower_bound(t.begin(), t.end(), tf) - t.begin());
      if (r == n || (r > 0 && tf - t[r - 1] < t[r] - tf)) --r;
      frame[r] = 1;
    }
  }
  std::vector<std::vector<double>> out = {t};
  std::mt19937_64 rng(o.seed);
  for (size_t c = 0; c < names.size(); ++c) {
    std::vector<double> col = *data[c];
    const auto it = o.noise.find(names[c]);
    if (it != o.noise.end() && it->second > 0.0) {
      std::normal_distribution<double> noise(0.0, it->second);
      for (double& x : col) x += noise(rng);
    }
    if (names[c] == "z" || names[c] == "zdot")
      for (size_t r = 0; r < n; ++r)
        if (!frame[r]) col[r] = NAN;
    if (o.channels.empty() || std::find(o.channels.begin(), o.channels.end(), names[c]) != o.channels.end())
      out.push_back(std::move(col));
  }
  return out;
}

// A smooth made-up trace at 1234.5 Hz (rows not on the camera's grid), 618 rows.
RingTrace MadeUpTrace() {
  RingTrace tr;
  for (int k = 0; k <= 617; ++k) {
    const double t = std::min(k / 1234.5, 0.5);
    tr.t.push_back(t);
    tr.v.push_back(170.0 * std::cos(377.0 * t));
    tr.i1.push_back(20.0 * std::sin(377.0 * t));
    tr.i2.push_back(-300.0 * std::sin(377.0 * t));
    tr.z.push_back(0.1 * t * t);
    tr.zdot.push_back(0.2 * t);
  }
  return tr;
}

bool SameBits(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST(MeasurementStream, RowByRowIsTheColumnWiseMeasurement) {
  const RingTrace tr = MadeUpTrace();
  for (const double z_rate : {0.0, 120.0, 617.25}) {
    MeasurementOptions o;
    o.noise = {{"v", 0.2}, {"i2", 3.0}, {"z", 1e-3}, {"zdot", 0.0}};
    o.seed = 7;
    o.z_rate = z_rate;
    o.channels = {"v", "i1", "z", "zdot"};  // i2 dropped: its draws still come before z's
    const auto expected = ColumnWise(tr, o);
    const MeasuredColumns m = Measure(tr, o);
    ASSERT_EQ(m.names, (std::vector<std::string>{"t", "v", "i1", "z", "zdot"}));
    ASSERT_EQ(m.columns.size(), expected.size());
    size_t frames = 0;
    for (size_t c = 0; c < expected.size(); ++c) {
      ASSERT_EQ(m.columns[c].size(), tr.t.size());
      for (size_t r = 0; r < tr.t.size(); ++r) {
        ASSERT_TRUE(SameBits(m.columns[c][r], expected[c][r])) << m.names[c] << " row " << r << " z_rate " << z_rate;
        if (c == 3) frames += !std::isnan(m.columns[c][r]);
      }
    }
    // Frames at k / z_rate up to the last row (617 / 1234.5 = 0.4998 s): 60 at 120 fps, 309 at
    // 617.25 fps (every other row); every row without a camera rate.
    EXPECT_EQ(frames, z_rate == 0.0 ? tr.t.size() : z_rate == 120.0 ? 60u : 309u);
  }
}

TEST(MeasurementStream, RefusesWhatMeasureRefuses) {
  MeasurementOptions o;
  o.z_rate = 2000.0;  // above the rows' 1234.5 Hz
  EXPECT_THROW(MeasurementStream::Ring(o, 618, 1234.5), InputError);
  o.z_rate = 120.0;
  EXPECT_THROW(MeasurementStream::TunedLc(o, 618, 1234.5), InputError);  // no camera channel
  o = {};
  o.noise = {{"q", 1.0}};
  EXPECT_THROW(MeasurementStream::Ring(o, 618, 1234.5), InputError);
}

}  // namespace
}  // namespace maglev::identify
