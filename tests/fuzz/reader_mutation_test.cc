// Seeded mutation test of every input reader, called in-process (fast enough for 300+
// mutations of each input kind in a few seconds). A mutated file must be either read, with
// every number it yields finite, or rejected with an InputError (exit status 2) or a
// SolverError (1); any other exception is the exit-3 "internal error" of a bug, and a crash or
// sanitizer report ends the test. MAGLEV_FUZZ_MUTATIONS sets the count per kind for longer
// runs by hand, MAGLEV_FUZZ_SEED the first seed (to replay one reported failure).
#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "common/errors.h"
#include "fuzz/mutator.h"
#include "fuzz/reader_checks.h"
#include "test_support.h"

namespace maglev {
namespace {

using testing::ReadFile;
using testing::SourcePath;
using testing::TempDir;

// At least 300 mutations of each kind (issue 14), the whole test well under 60 s in Release.
constexpr int kDefaultMutations = 300;

using fuzz::Reader;

struct Tally {
  int accepted = 0, input_errors = 0, solver_errors = 0;
  std::vector<std::string> failures;
};

// Reads `seeds` unmutated (they must be accepted: else nothing below tests the accepting
// path), then MutationCount() mutations of them, cycling through the seeds.
void FuzzReader(const std::vector<std::string>& seed_files, const std::string& extension,
                const Reader& read, uint64_t first_seed) {
  TempDir dir;
  const std::string path = dir.path() + "/input" + extension;
  std::vector<std::string> seeds;
  for (const std::string& f : seed_files) {
    seeds.push_back(ReadFile(f));
    ASSERT_FALSE(seeds.back().empty()) << f;
    std::ofstream(path, std::ios::binary) << seeds.back();
    ASSERT_EQ(read(path), "") << f << " unmutated";
  }
  Tally tally;
  const uint64_t first = fuzz::FirstSeed(first_seed);
  const int count = fuzz::MutationCount(kDefaultMutations);
  for (int i = 0; i < count; ++i) {
    const uint64_t seed = first + static_cast<uint64_t>(i);
    const size_t which = seed % seeds.size();
    const fuzz::Mutation m = fuzz::Mutate(seeds[which], seed);
    std::ofstream(path, std::ios::binary) << m.text;
    if (std::getenv("MAGLEV_FUZZ_VERBOSE")) std::cerr << "seed " << seed << ": " << m.description << "\n";
    const std::string where = "seed " + std::to_string(seed) + " (" + seed_files[which] + ": " + m.description + "): ";
    try {
      const std::string problem = read(path);
      if (problem.empty())
        ++tally.accepted;
      else
        tally.failures.push_back(where + "accepted with a non-finite number: " + problem);
    } catch (const InputError&) {
      ++tally.input_errors;
    } catch (const SolverError&) {
      ++tally.solver_errors;
    } catch (const std::exception& e) {
      tally.failures.push_back(where + "exception other than InputError/SolverError (exit 3): " + e.what());
    }
  }
  std::ostringstream failures;
  for (size_t k = 0; k < tally.failures.size() && k < 10; ++k) failures << tally.failures[k] << "\n";
  EXPECT_TRUE(tally.failures.empty()) << tally.failures.size() << " of " << count << " mutations failed:\n"
                                      << failures.str();
  // Both outcomes must occur, or the mutations do not reach the reader's checks (or its
  // accepting path): ~1/3 of the mutations touch a comment or keep a valid value.
  EXPECT_GT(tally.accepted, 0);
  EXPECT_GT(tally.input_errors, 0);
  std::cout << count << " mutations from seed " << first << ": " << tally.accepted << " accepted, "
            << tally.input_errors << " input errors, " << tally.solver_errors << " solver errors\n";
}

// Distinct seed ranges per kind, so that the kinds do not replay the same mutation choices.
TEST(ReaderMutation, RingModelToml) {
  FuzzReader({SourcePath("datasets/thomson_ring/maximov2020.toml"),
              SourcePath("datasets/thomson_ring/maximov2020_semi_empirical.toml")},
             ".toml", fuzz::ReadRingModel, 1000000);
}

TEST(ReaderMutation, GeometryToml) {
  FuzzReader({SourcePath("datasets/thomson_ring/maximov2020_geometry.toml")}, ".toml", fuzz::ReadGeometry, 2000000);
}

TEST(ReaderMutation, TunedLcToml) {
  FuzzReader({SourcePath("datasets/tuned_lc/jin_higuchi1996.toml")}, ".toml", fuzz::ReadLcModel, 3000000);
}

TEST(ReaderMutation, TraceCsv) {
  FuzzReader({SourcePath("datasets/thomson_ring/traces/dialects/canonical.csv"),
              SourcePath("datasets/thomson_ring/traces/dialects/units.csv")},
             ".csv", fuzz::ReadRingTrace, 4000000);
}

// The dialects of datasets/dialects (docs/file_formats.md): a headerless Latin-1 log read by
// position, LabVIEW files (one and two segments) and the MAT v4 and v5 files (binary: libmatio
// must refuse what it cannot read; v7.3's HDF5 is left to the libFuzzer harness).
TEST(ReaderMutation, HeaderlessLatin1Trace) {
  FuzzReader({SourcePath("datasets/dialects/headerless_latin1_100hz.txt")}, ".txt", fuzz::ReadHeaderlessTrace, 4100000);
}

TEST(ReaderMutation, LabviewTrace) {
  FuzzReader({SourcePath("datasets/dialects/labview.lvm"), SourcePath("datasets/dialects/labview_segments.lvm")}, ".lvm",
             fuzz::ReadLvmTrace, 4200000);
}

TEST(ReaderMutation, MatTrace) {
  FuzzReader({SourcePath("datasets/dialects/ball_vectors_v4.mat"), SourcePath("datasets/dialects/ball_matrix_v5.mat")},
             ".mat", fuzz::ReadMatTrace, 4300000);
}

TEST(ReaderMutation, HeightsCsv) {
  FuzzReader({SourcePath("datasets/thomson_ring/heights_synthetic.csv")}, ".csv", fuzz::CurveReader("V_rms", "z"),
             5000000);
}

TEST(ReaderMutation, CurveCsv) {
  FuzzReader({SourcePath("tests/reports/fixtures/mz_curve.csv")}, ".csv", fuzz::CurveReader("z", "M"), 6000000);
}

TEST(ReaderMutation, InductanceGapCsv) {
  FuzzReader({SourcePath("datasets/tuned_lc/inductance_gap.csv")}, ".csv", fuzz::CurveReader("x", "L"), 6500000);
}

TEST(ReaderMutation, ResultsJson) {
  FuzzReader({SourcePath("tests/reports/fixtures/exponential_fit.json"),
              SourcePath("tests/reports/fixtures/lab_calibration.json")},
             ".json", fuzz::ReadResultsJson, 7000000);
}

TEST(ReaderMutation, BaselineJson) {
  FuzzReader({SourcePath("reports/baselines/tuned_lc_jin_higuchi1996.json")}, ".json", fuzz::ReadBaselineJson, 8000000);
}

TEST(ReaderMutation, TolerancesToml) {
  FuzzReader({SourcePath("tests/fuzz/seeds/tolerances.toml")}, ".toml", fuzz::ReadTolerances, 9000000);
}

}  // namespace
}  // namespace maglev
