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
  const auto inf = dir.File("inf.csv", "t,v\n0,inf\n");
  ExpectInputError([&] { ReadCsv(inf); }, {inf + ":2", "finite"});
  const auto cells = dir.File("c.csv", "t,v\n0,1,2\n");
  ExpectInputError([&] { ReadCsv(cells); }, {cells + ":2", "expected 2 cells"});
  const auto unsorted = dir.File("u.csv", "t,v\n0,1\n0.2,1\n0.1,1\n");
  const CsvTable u = ReadCsv(unsorted);
  ExpectInputError([&] { u.RequireStrictlyIncreasing(u.Require("t")); },
                   {unsorted + ":4", "strictly increasing"});
  const auto no_t = dir.File("no_t.csv", "time,v\n0,1\n");
  const CsvTable nt = ReadCsv(no_t);
  ExpectInputError([&] { nt.Require("t"); }, {no_t, "missing column 't'", "found: time, v"});
  const auto unit = dir.File("unit.csv", "t [fortnight],v\n0,1\n");
  ExpectInputError([&] { ReadCsv(unit); }, {unit + ":1", "'t [fortnight]'", "unknown unit 'fortnight'"});
  const auto comma = dir.File("comma.csv", "t;v\n0;1,5\n");
  ExpectInputError([&] { ReadCsv(comma); }, {comma + ":2", "'1,5'", "--decimal-comma"});
}

TEST(Csv, MissingValuesAreNotSampled) {
  // An empty cell, NaN (any case), - and NA mean "not sampled"; the other cells are read.
  TempDir dir;
  const CsvTable t = ReadCsv(dir.File("m.csv", "t,z\n0,\n1,NaN\n2,nan\n3,-\n4,NA\n5,0.5\n"));
  ASSERT_EQ(t.rows(), 6u);
  for (size_t r = 0; r < 5; ++r) EXPECT_EQ(t.present[1][r], 0) << r;
  EXPECT_EQ(t.present[1][5], 1);
  EXPECT_EQ(t.columns[1][5], 0.5);
}

TEST(Csv, UnitsInHeadersAreConvertedToSi) {
  // 1 ms = 1e-3 s, 1 mA = 1e-3 A, 1 mm/s = 1e-3 m/s, 1 kOhm = 1e3 Ohm, 1 g = 1e-3 kg.
  TempDir dir;
  const CsvTable t = ReadCsv(dir.File("u.csv", "T [ms],I1 (mA),zdot [mm/s],R (kOhm),m [g]\n2,3,4,5,6\n"));
  EXPECT_EQ(t.names, (std::vector<std::string>{"T", "I1", "zdot", "R", "m"}));
  EXPECT_EQ(t.units, (std::vector<std::string>{"s", "A", "m/s", "Ohm", "kg"}));
  const double expected[] = {2e-3, 3e-3, 4e-3, 5e3, 6e-3};
  for (size_t c = 0; c < 5; ++c) EXPECT_NEAR(t.columns[c][0], expected[c], 1e-15 * expected[c]) << c;
  EXPECT_EQ(t.Find("t"), std::optional<size_t>(0));  // names match ignoring case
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
