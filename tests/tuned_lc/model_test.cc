#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/errors.h"
#include "test_support.h"
#include "tests/tuned_lc/test_util.h"
#include "tuned_lc/static_state.h"

namespace maglev {
namespace {

TEST(TunedLcStatic, TableOneCurrents) {
  const TunedLcStatic s = ComputeTunedLcStatic(testing::JinHiguchi().nominal);
  // Table I prints A_e = 2.23 A and B_e = -0.889 A (3 significant digits); eq 9 from the
  // table's C, R, E, f, L_e gives 2.2299 and -0.8903: agreement to the printed rounding
  // (half a unit in the last digit: 0.005 A and 0.0005 A, with B_e allowed 0.0015 A since
  // -0.8903 rounds to -0.890, not -0.889: Table I is off by one in its last digit).
  EXPECT_NEAR(s.A_e, 2.23, 0.005);
  EXPECT_NEAR(s.B_e, -0.889, 0.0015);
  // rho = 1/(C w) - L_e w < 0: the circuit is tuned above resonance (L_e > 1/(C w^2)),
  // which is what makes the suspension statically stable (section 2).
  EXPECT_LT(s.rho, 0.0);
  // Eq 10 by hand: F_e = 5.75/4 * (2.2299^2 + 0.8903^2) = 8.287 N (to 1e-3 N, the hand
  // computation's rounding).
  EXPECT_NEAR(s.F_e, 8.287, 1e-3);
}

TEST(TunedLcModel, LocalInductanceConversionRoundTrips) {
  const TunedLcModel m = testing::JinHiguchi();
  const TunedLcInductance& l = m.nominal.inductance;
  // FromLocal inverts L, dL/dx, d2L/dx2 at x_e; the round trip is exact up to rounding (1e-12
  // relative, a few ulps through three divisions).
  EXPECT_NEAR(l.L(1.4e-3), 19.2e-3, 1e-12 * 19.2e-3);
  EXPECT_NEAR(l.dL(1.4e-3), -5.75, 1e-12 * 5.75);
  EXPECT_NEAR(l.d2L(1.4e-3), 5000.0, 1e-12 * 5000.0);
  // k2 = -2 K_x/K_2x - x_e = 2.3 mm - 1.4 mm = 0.9 mm (hand computation).
  EXPECT_NEAR(l.k2, 0.9e-3, 1e-15);
}

// Writes `text` to a fresh file and returns the InputError message of loading it.
std::string LoadError(const std::string& name, const std::string& text) {
  const testing::TempDir dir;
  const std::string path = dir.File(name + ".toml", text);
  try {
    LoadTunedLcModel(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

const char* kValid = R"(system = "tuned_lc"
[circuit]
C = 9.54e-6
R = 16.4
E = 42.4
f = 400.0
[inductance]
L_e = 19.2e-3
K_x = -5.75
K_2x = 5000.0
x_e = 1.4e-3
[mechanics]
m = 1.07
restoring = "spring"
K_s = 13435.0
[controller]
Kp = 0.94
T = 0.01
n = 5
sign = -1
)";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(TunedLcModel, BadInputNamesKeyAndReason) {
  // The valid text loads (so each failure below is caused by its one edit).
  EXPECT_EQ(LoadError("valid", kValid), "no error");
  // Each message must name the key and say why (docs/file_formats.md).
  EXPECT_NE(LoadError("negR", Replace(kValid, "R = 16.4", "R = -16.4")).find("circuit.R"),
            std::string::npos);
  EXPECT_NE(LoadError("unknown", Replace(kValid, "f = 400.0", "f = 400.0\nfoo = 1")).find("unknown key"),
            std::string::npos);
  EXPECT_NE(LoadError("Kx", Replace(kValid, "K_x = -5.75", "K_x = 5.75")).find("must be < 0"),
            std::string::npos);
  // K_2x so large that -2 K_x/K_2x < x_e: k2 would be negative.
  EXPECT_NE(LoadError("k2", Replace(kValid, "K_2x = 5000.0", "K_2x = 50000.0")).find("k2"),
            std::string::npos);
  EXPECT_NE(LoadError("sign", Replace(kValid, "sign = -1", "sign = 2")).find("controller.sign"),
            std::string::npos);
  EXPECT_NE(LoadError("system", Replace(kValid, "tuned_lc", "thomson_ring")).find("tuned_lc"),
            std::string::npos);
  EXPECT_NE(LoadError("missing", Replace(kValid, "m = 1.07\n", "")).find("mechanics.m"),
            std::string::npos);
}

TEST(TunedLcModel, RobustSetsOverrideNominal) {
  const std::string text = std::string(kValid) + "[robust.sets.1]\nm = 1.2\n[robust.sets.2]\nC = 9.4e-6\n";
  const testing::TempDir dir;
  const TunedLcModel m = LoadTunedLcModel(dir.File("robust.toml", text));
  ASSERT_EQ(m.robust_sets.size(), 2u);  // two tables given
  EXPECT_EQ(m.robust_sets[0].parameters.m, 1.2);      // overridden exactly as written
  EXPECT_EQ(m.robust_sets[0].parameters.C, 9.54e-6);  // others inherited
  EXPECT_EQ(m.robust_sets[1].parameters.C, 9.4e-6);
}

// Every parameter of `got` equals `want` to 1e-15 relative (17 printed digits read back).
void ExpectSameParameters(const TunedLcParameters& got, const TunedLcParameters& want) {
  auto near = [](double a, double b) { EXPECT_NEAR(a, b, 1e-15 * std::abs(b)); };
  near(got.C, want.C);
  near(got.R, want.R);
  near(got.E, want.E);
  near(got.f, want.f);
  near(got.inductance.L_inf, want.inductance.L_inf);
  near(got.inductance.k1, want.inductance.k1);
  near(got.inductance.k2, want.inductance.k2);
  near(got.x_e, want.x_e);
  near(got.m, want.m);
  EXPECT_EQ(got.restoring, want.restoring);
  near(got.K_s, want.K_s);
  near(got.g, want.g);
}

// Format -> file -> Load gives back `want` (the loaded original), and formatting again gives
// the same text.
void ExpectRoundTrip(const TunedLcModel& want) {
  const testing::TempDir dir;
  const std::string text = FormatTunedLcModel(want);
  const TunedLcModel got = LoadTunedLcModel(dir.File("model.toml", text));
  ExpectSameParameters(got.nominal, want.nominal);
  EXPECT_NEAR(got.gains.Kp, want.gains.Kp, 1e-15 * want.gains.Kp);
  EXPECT_NEAR(got.gains.T, want.gains.T, 1e-15 * want.gains.T);
  EXPECT_EQ(got.gains.n, want.gains.n);
  EXPECT_EQ(got.gains.sign, want.gains.sign);
  const TunedLcDesignBounds& b = got.design;
  const TunedLcDesignBounds& w = want.design;
  EXPECT_EQ(b.Kp_min, w.Kp_min);
  EXPECT_EQ(b.Kp_max, w.Kp_max);
  EXPECT_EQ(b.T_min, w.T_min);
  EXPECT_EQ(b.T_max, w.T_max);
  EXPECT_EQ(b.n_min, w.n_min);
  EXPECT_EQ(b.n_max, w.n_max);
  EXPECT_EQ(b.min_damping, w.min_damping);
  EXPECT_EQ(b.max_gain, w.max_gain);
  ASSERT_EQ(got.robust_sets.size(), want.robust_sets.size());
  for (size_t k = 0; k < want.robust_sets.size(); ++k) {
    EXPECT_EQ(got.robust_sets[k].name, want.robust_sets[k].name);
    ExpectSameParameters(got.robust_sets[k].parameters, want.robust_sets[k].parameters);
  }
  EXPECT_EQ(FormatTunedLcModel(got), text);
}

TEST(TunedLcModelFormat, JinHiguchiRoundTrips) {
  // Expectation: the loaded original file (given by L_e, K_x, K_2x; written as L_inf, k1, k2).
  const TunedLcModel original = testing::JinHiguchi();
  ExpectRoundTrip(original);
  const std::string text = FormatTunedLcModel(original);
  EXPECT_NE(text.find("[inductance]"), std::string::npos);
  EXPECT_EQ(text.find("L_e"), std::string::npos);
  EXPECT_EQ(text.find("[design]"), std::string::npos);  // all bounds at their defaults
  EXPECT_EQ(text.find("[robust"), std::string::npos);
}

TEST(TunedLcModelFormat, GravityModelWithDesignAndRobustSetsRoundTrips) {
  // Gravity restoring (E derived, so not written), non-default design bounds, and robust sets
  // using every override kind, including an empty set equal to nominal.
  const std::string text = Replace(Replace(Replace(kValid, "E = 42.4\n", ""),
      "L_e = 19.2e-3\nK_x = -5.75\nK_2x = 5000.0", "L_inf = 5.975e-3\nk1 = 3.04175e-5\nk2 = 0.9e-3"),
      "restoring = \"spring\"\nK_s = 13435.0", "restoring = \"gravity\"\ng = 9.81") +
      "[design]\nKp_max = 5.0\nn_min = 3\nmin_damping = 0.1\nmax_gain = 12.5\n"
      "[robust.sets.1]\nm = 1.2\nk1_scale = 1.1\n"
      "[robust.sets.2]\nC = 9.4e-6\nR = 17.0\nf = 410.0\nx_e = 1.5e-3\nL_inf_scale = 0.95\n"
      "[robust.sets.3]\n";
  const testing::TempDir dir;
  const TunedLcModel original = LoadTunedLcModel(dir.File("gravity.toml", text));
  ASSERT_EQ(original.nominal.restoring, TunedLcRestoring::kGravity);
  ASSERT_EQ(original.robust_sets.size(), 3u);
  ExpectRoundTrip(original);
  const std::string out = FormatTunedLcModel(original);
  EXPECT_EQ(out.find("\nE = "), std::string::npos);  // gravity: E follows from F_e = m g
  EXPECT_NE(out.find("[design]\nKp_max = 5"), std::string::npos);
  EXPECT_EQ(out.find("T_min"), std::string::npos);  // default bounds are left out
  EXPECT_NE(out.find("[robust.sets.3]\n"), std::string::npos);
}

TEST(TunedLcModelFormat, HeaderLinesBecomeLeadingComments) {
  const std::string text =
      FormatTunedLcModel(testing::JinHiguchi(), {"identified from run 7", "second line"});
  EXPECT_EQ(text.rfind("# identified from run 7\n# second line\nsystem = \"tuned_lc\"\n", 0), 0u);
}

}  // namespace
}  // namespace maglev
