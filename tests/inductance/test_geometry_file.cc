// The geometry file and the `maglev inductance` command: errors name file, key and reason;
// bad input exits with status 2.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/wait.h>

#include "common/errors.h"
#include "inductance/geometry.h"
#include "inductance/geometry_curve.h"
#include "inductance/z_grid.h"
#include "io/csv.h"
#include "test_support.h"

namespace maglev {
namespace {

const char* kGood =
    "[coil]\na = 0.021\nh_a = 0.03\nw_a = 0.08\nN_a = 1140\n"
    "[ring]\nb = 0.0215\nh_b = 0.012\nw_b = 0.015\n"
    "[core]\nR = 0.02\nmu_r = 300\n";

std::string ErrorOf(const std::string& content) {
  const testing::TempDir dir;
  const std::string path = dir.File("bad.toml", content);
  try {
    LoadGeometry(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// Each message names the file, the dotted key and the reason (docs/file_formats.md).
TEST(GeometryFile, ErrorsNameFileKeyAndReason) {
  const testing::TempDir dir;
  const CoilRingGeometry g = LoadGeometry(dir.File("good.toml", kGood));
  EXPECT_EQ(g.ring.N, 1.0);  // N_b defaults to 1
  EXPECT_EQ(g.coil.N, 1140.0);

  std::string e = ErrorOf(std::string(kGood) + "color = 3\n");
  EXPECT_NE(e.find("bad.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("core.color"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;

  e = ErrorOf("[coil]\na = 0.021\nh_a = -0.03\nw_a = 0.08\nN_a = 1140\n[ring]\nb = 0.03\nh_b = 0.01\nw_b = 0.01\n");
  EXPECT_NE(e.find("coil.h_a"), std::string::npos) << e;
  EXPECT_NE(e.find("must be in [1e-06, 10] m"), std::string::npos) << e;

  e = ErrorOf("[coil]\na = 0.021\nh_a = 0.03\nw_a = 0.08\nN_a = 1140\n[ring]\nb = 0.03\nh_b = 0.01\nw_b = 0.01\n"
              "[core]\nR = 0.025\nmu_r = 100\n");
  EXPECT_NE(e.find("core.R"), std::string::npos) << e;
  EXPECT_NE(e.find("coil bore"), std::string::npos) << e;

  e = ErrorOf("[coil]\na = 0.021\nh_a = 0.03\nw_a = 0.08\nN_a = 1140\n[ring]\nb = 0.03\nh_b = 0.01\nw_b = 0.01\n"
              "[core]\nR = 0.02\nmu_r = 100\nsigma = 1e6\n");
  EXPECT_NE(e.find("core.f"), std::string::npos) << e;

  e = ErrorOf("[coil]\na = 0.021\nh_a = 0.03\nw_a = 0.08\n[ring]\nb = 0.03\nh_b = 0.01\nw_b = 0.01\n");
  EXPECT_NE(e.find("coil.N_a"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
}

// Intersecting cross-sections are rejected with the z named; touching is allowed.
TEST(GeometryFile, IntersectionRejected) {
  const testing::TempDir dir;
  const CoilRingGeometry g = LoadGeometry(dir.File("good.toml", kGood));
  try {
    ComputeGeometryCurve(g, {0.0, -0.005});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("z = -0.005"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("intersects"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(CrossSectionsIntersect(g, 0.0));              // face contact
  EXPECT_FALSE(CrossSectionsIntersect(g, -0.08 - 0.015));   // ring just below the coil
}

TEST(ZGrid, ParsesAndRejects) {
  EXPECT_EQ(ParseZGrid("0:0.3:0.001").size(), 301u);
  EXPECT_DOUBLE_EQ(ParseZGrid("0:0.3:0.001").back(), 0.3);
  EXPECT_EQ(ParseZGrid("0.05").size(), 1u);
  for (const char* bad : {"", "a", "0:1", "0:1:0", "1:0:0.1", "0:1:x", "0:1:0.1:3", "nan"}) {
    EXPECT_THROW(ParseZGrid(bad), InputError) << bad;
  }
}

int RunCli(const std::string& args) {
  const std::string cmd = std::string(MAGLEV_CLI) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// End to end: a good run writes the five columns and the error comment; bad geometry, an
// intersecting z and a bad --z spec exit with status 2 (bad input, cli/main.cc).
TEST(InductanceCli, WritesCurveAndExitsTwoOnBadInput) {
  const testing::TempDir dir;
  const std::string good = dir.File("good.toml", kGood);
  const std::string out = dir.File("curve.csv");
  ASSERT_EQ(RunCli("inductance --geometry " + good + " --z 0:0.02:0.01 --out " + out), 0);
  const CsvTable t = ReadCsv(out);
  ASSERT_EQ(t.rows(), 3u);
  for (const char* c : {"z", "M", "dM_dz", "M_air", "M_core"}) EXPECT_TRUE(t.Find(c)) << c;
  std::ifstream in(out);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(all.find("# max estimated relative error"), std::string::npos);

  const std::string bad = dir.File("neg.toml", "[coil]\na = -0.021\nh_a = 0.03\nw_a = 0.08\nN_a = 1\n[ring]\nb = 0.03\nh_b = 0.01\nw_b = 0.01\n");
  EXPECT_EQ(RunCli("inductance --geometry " + bad + " --z 0.01"), 2);
  EXPECT_EQ(RunCli("inductance --geometry " + good + " --z -0.01"), 2);  // intersects
  EXPECT_EQ(RunCli("inductance --geometry " + good + " --z 0:1:-1"), 2);
  EXPECT_EQ(RunCli("inductance --geometry /nonexistent.toml --z 0.01"), 2);
}

}  // namespace
}  // namespace maglev
