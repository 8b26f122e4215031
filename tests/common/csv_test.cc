#include "io/csv.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/errors.h"
#include "test_support.h"

namespace maglev {
namespace {

using testing::TempDir;

// Expects an InputError whose message contains every fragment (file, line, column, reason).
template <typename F>
void ExpectInputError(F&& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    for (const auto& frag : fragments)
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos)
          << "message '" << e.what() << "' lacks '" << frag << "'";
  }
}

TEST(Csv, ReadsHeaderCommentsAndEmptyCells) {
  TempDir dir;
  const auto path = dir.File("a.csv", "# camera at 120 fps\nt,i1,z\n0,1.5,0.01\n0.001,2.5,\n0.002,3,0.02\n");
  const CsvTable t = ReadCsv(path);
  ASSERT_EQ(t.rows(), 3u);
  const size_t z = t.Require("z");
  // Expectation: the file above — z is missing on the second row only.
  EXPECT_EQ(t.present[z][1], 0);
  EXPECT_EQ(t.Values(z), (std::vector<double>{0.01, 0.02}));
  EXPECT_EQ(t.lines[2], 5);  // 1-based line of the third data row (after comment and header)
  EXPECT_NO_THROW(t.RequireStrictlyIncreasing(t.Require("t")));
}

TEST(Csv, ErrorsNameFileLineAndColumn) {
  TempDir dir;
  const auto bad_number = dir.File("n.csv", "t,v\n0,1\n0.1,abc\n");
  ExpectInputError([&] { ReadCsv(bad_number); }, {bad_number + ":3", "'v'", "abc"});
  const auto nan = dir.File("nan.csv", "t,v\n0,nan\n");
  ExpectInputError([&] { ReadCsv(nan); }, {nan + ":2", "finite"});
  const auto cells = dir.File("c.csv", "t,v\n0,1,2\n");
  ExpectInputError([&] { ReadCsv(cells); }, {cells + ":2", "expected 2 cells"});
  const auto unsorted = dir.File("u.csv", "t,v\n0,1\n0.2,1\n0.1,1\n");
  const CsvTable u = ReadCsv(unsorted);
  ExpectInputError([&] { u.RequireStrictlyIncreasing(u.Require("t")); },
                   {unsorted + ":4", "strictly increasing"});
  const auto no_t = dir.File("no_t.csv", "time,v\n0,1\n");
  const CsvTable nt = ReadCsv(no_t);
  ExpectInputError([&] { nt.Require("t"); }, {no_t, "missing column 't'"});
}

TEST(Csv, WritesAtomicallyAndRoundTrips) {
  TempDir dir;
  const auto path = dir.path() + "/out.csv";
  WriteCsv(path, {"t", "z"}, {{0.0, 0.5}, {1.0 / 3.0, std::nan("")}});
  const CsvTable t = ReadCsv(path);
  // 17 significant digits round-trip a double exactly; NaN is written as an empty cell.
  EXPECT_EQ(t.columns[1][0], 1.0 / 3.0);
  EXPECT_EQ(t.present[1][1], 0);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp." + std::to_string(getpid())));
}

}  // namespace
}  // namespace maglev
