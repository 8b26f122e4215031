// The fitted sensor parameters travel with the fitted model (io/model_sensors.h): `identify
// --free z.delay,z.offset --out-model fitted.toml` writes them in its [sensors] table, and
// `validate --model fitted.toml` without --sensors predicts what the fit predicted, with no
// misfit. Expectation: the fit's own fitted trace (--fitted-traces) at every row.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "io/csv.h"
#include "test_support.h"

namespace maglev {
namespace {

using testing::ReadFile;
using testing::RunMaglev;
using testing::SourcePath;
using testing::TempDir;

// The largest |a − b| of column `name` over the rows of two CSV files with the same rows.
double LargestDifference(const std::string& a, const std::string& b, const std::string& name) {
  const CsvTable x = ReadCsv(a), y = ReadCsv(b);
  EXPECT_EQ(x.rows(), y.rows());
  const size_t cx = x.Require(name), cy = y.Require(name);
  double worst = 0.0;
  for (size_t r = 0; r < std::min(x.rows(), y.rows()); ++r) worst = std::max(worst, std::fabs(x.columns[cx][r] - y.columns[cy][r]));
  return worst;
}

TEST(ModelSensors, TheFittedModelFilePredictsAsTheFitDid) {
  TempDir dir;
  const std::string truth = SourcePath("datasets/thomson_ring/traces/truth.toml");
  const std::string trace = dir.File("a.csv");
  const auto sim = RunMaglev("simulate --model " + truth + " --V-rms 170 --duration 0.3 --noise i1=0.05,v=0.2,z=0.001 "
                             "--seed 3 --z-rate 120 --channels v,i1,z --out " + trace);
  ASSERT_EQ(sim.status, 0) << sim.output;
  const std::string fitted = dir.path() + "/fitted.toml", fit_dir = dir.path() + "/fit", pred_dir = dir.path() + "/pred";
  const auto id = RunMaglev("identify --model " + truth + " --trace " + trace + " --free z.delay,z.offset --starts 1 "
                            "--noise i1=0.05,z=0.001 --out-model " + fitted + " --fitted-traces " + fit_dir);
  ASSERT_EQ(id.status, 0) << id.output;
  const std::string model_text = ReadFile(fitted);
  ASSERT_NE(model_text.find("[sensors]"), std::string::npos) << model_text;
  EXPECT_NE(model_text.find("\"z.delay\" = "), std::string::npos) << model_text;
  EXPECT_NE(model_text.find("\"z.offset\" = "), std::string::npos) << model_text;
  const auto val = RunMaglev("validate --model " + fitted + " --trace " + trace + " --noise i1=0.05,z=0.001 "
                             "--predicted " + pred_dir);
  ASSERT_EQ(val.status, 0) << val.output;
  EXPECT_EQ(val.output.find("misfit"), std::string::npos) << val.output;
  // The same prediction: both are the model with the same sensors at the same rows, at the
  // rig's default rtol (1e-6 of a 0.2 m jump is 2e-7 m; the offset alone is ~1e-4 m).
  const double same = LargestDifference(fit_dir + "/a_fit.csv", pred_dir + "/a_predicted.csv", "z");
  EXPECT_LT(same, 1e-6) << same;
  // Without its [sensors] table the model file predicts another z (the test can fail).
  const std::string bare = dir.File("bare.toml", model_text.substr(0, model_text.find("\n[sensors]")) + "\n");
  const auto val2 = RunMaglev("validate --model " + bare + " --trace " + trace + " --noise i1=0.05,z=0.001 "
                              "--predicted " + dir.path() + "/bare");
  ASSERT_NE(val2.status, 3) << val2.output;
  EXPECT_GT(LargestDifference(fit_dir + "/a_fit.csv", dir.path() + "/bare/a_predicted.csv", "z"), 10.0 * same + 1e-7);
  // A malformed [sensors] key is refused naming the file, line and key.
  const std::string bad = dir.File("bad.toml", model_text + "\"z.bogus\" = 1\n");
  const auto val3 = RunMaglev("validate --model " + bad + " --trace " + trace);
  EXPECT_EQ(val3.status, 2) << val3.output;
  EXPECT_NE(val3.output.find("z.bogus"), std::string::npos) << val3.output;
}

}  // namespace
}  // namespace maglev
