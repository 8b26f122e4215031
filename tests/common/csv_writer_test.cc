#include "io/csv_writer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "io/csv.h"
#include "test_support.h"

namespace maglev {
namespace {

using testing::TempDir;

std::string Text(double v) {
  char buf[kCsvNumberMaxChars];
  return std::string(buf, FormatCsvNumber(buf, v));
}

uint64_t Bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// The significant digits of a decimal text ("-0.000120" → 2, "5000" → 1, "0" → 0).
int SignificantDigits(const std::string& text) {
  std::string digits;
  for (char c : text) {
    if (c == 'e' || c == 'E') break;
    if (c >= '0' && c <= '9') digits.push_back(c);
  }
  const size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 0;
  const size_t last = digits.find_last_not_of('0');
  return static_cast<int>(last - first + 1);
}

// Whether some decimal of `digits` significant digits reads back as v. The candidates are the
// correctly rounded one (printf's %.*e) and its two neighbours in the last digit: every other
// decimal of that length lies farther from v on one side than one of these three, so it reads
// back as v only if one of them does (the interval that rounds to v is convex).
bool ShorterRoundTrips(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, std::fabs(v));
  const char* e = std::strchr(buf, 'e');
  std::string mantissa(static_cast<const char*>(buf), e);
  mantissa.erase(std::remove(mantissa.begin(), mantissa.end(), '.'), mantissa.end());
  const long long m = std::stoll(mantissa);
  const int exponent = std::atoi(e + 1) - (digits - 1);
  for (long long candidate : {m - 1, m, m + 1}) {
    if (candidate <= 0) continue;
    const std::string text = std::to_string(candidate) + "e" + std::to_string(exponent);
    if (std::strtod(text.c_str(), nullptr) == std::fabs(v)) return true;
  }
  return false;
}

// The characters of `v` in scientific notation with `digits` significant digits, as to_chars
// and printf write it ("-1.5e-07": a sign, the digits, a point unless one digit, "e", a signed
// exponent of at least two digits).
size_t ScientificLength(double v, int digits) {
  char buf[64];
  return static_cast<size_t>(std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v));
}

// Every double is written in its shortest round-trip form: strtod reads the text back bit for
// bit, and (checked independently of to_chars, with printf's correct rounding) no decimal with
// one significant digit fewer reads back as the same double, or, for a text written as an
// integer (fixed notation, exact digits: "864007676919903744"), the text is no longer than the
// shortest scientific form. 50 000 random bit patterns cover every exponent, subnormals
// included; then the edge cases by name.
TEST(CsvWriter, NumbersAreShortestAndRoundTripBitForBit) {
  std::mt19937_64 rng(33);
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.0,
                                0.1,
                                1.0 / 3.0,
                                5000.0,
                                2e-4,
                                1e22,
                                1e23,
                                9007199254740993.0,
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::denorm_min(),
                                -std::numeric_limits<double>::denorm_min(),
                                std::nextafter(std::numeric_limits<double>::min(), 0.0),
                                std::numeric_limits<double>::max(),
                                -std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::epsilon(),
                                std::ldexp(1.0, -1074 + 52),
                                std::ldexp(1.0, 1023)};
  while (values.size() < 50000) {
    double v;
    const uint64_t b = rng();
    std::memcpy(&v, &b, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  for (double v : values) {
    const std::string text = Text(v);
    ASSERT_LE(text.size(), 24u) << text;
    ASSERT_EQ(Bits(std::strtod(text.c_str(), nullptr)), Bits(v)) << text;
    const int digits = SignificantDigits(text);
    if (text.find_first_of(".e") != std::string::npos || digits <= 1) {
      if (digits > 1) {
        ASSERT_FALSE(ShorterRoundTrips(v, digits - 1)) << text << " is not the shortest";
      }
    } else {
      int fewest = std::min(digits, 17);  // 17 digits always read back
      while (fewest > 1 && ShorterRoundTrips(v, fewest - 1)) --fewest;
      ASSERT_LE(text.size(), ScientificLength(v, fewest)) << text << " is not the shortest";
    }
    char old[32];
    std::snprintf(old, sizeof old, "%.17g", v);  // the former formatter
    ASSERT_LE(text.size(), std::strlen(old)) << text << " against " << old;
  }
  EXPECT_EQ(Text(-0.0), "-0");
  EXPECT_EQ(Text(0.5), "0.5");
  EXPECT_EQ(Text(std::numeric_limits<double>::denorm_min()), "5e-324");
  EXPECT_EQ(Text(std::nan("")), "");  // not sampled: an empty cell
}

TEST(CsvWriter, RowsAndPreamble) {
  std::string out;
  AppendCsvPreamble(out, {"t", "z"}, {"a comment"});
  const double row[2] = {0.25, std::nan("")};
  AppendCsvRow(out, row, 2);
  EXPECT_EQ(out, "# a comment\nt,z\n0.25,\n");
}

// A streamed file of many rows (several 64 kB flushes) reads back exactly; it appears only at
// Commit, and a writer destroyed before Commit (the producer threw) leaves no file and no
// temporary behind.
TEST(CsvWriter, StreamsAtomically) {
  TempDir dir;
  const std::string path = dir.path() + "/trace.csv";
  const std::string temp = path + ".tmp." + std::to_string(getpid());
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  std::vector<std::vector<double>> columns(3);
  {
    CsvWriter writer(path, {"t", "a", "b"}, {"streamed"});
    for (int r = 0; r < 20000; ++r) {
      const double row[3] = {r * 2e-4, normal(rng), std::exp(10.0 * normal(rng))};
      for (int c = 0; c < 3; ++c) columns[c].push_back(row[c]);
      writer.Row(row);
    }
    EXPECT_EQ(writer.rows(), 20000u);
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_TRUE(std::filesystem::exists(temp));
    writer.Commit();
  }
  const CsvTable t = ReadCsv(path);
  ASSERT_EQ(t.rows(), 20000u);
  for (int c = 0; c < 3; ++c)
    for (size_t r = 0; r < t.rows(); ++r) ASSERT_EQ(t.columns[c][r], columns[c][r]);
  std::ifstream in(path);
  std::stringstream written;
  written << in.rdbuf();
  EXPECT_EQ(written.str(), FormatCsv({"t", "a", "b"}, columns, {"streamed"}));  // one formatter

  const std::string failed = dir.path() + "/failed.csv";
  try {
    CsvWriter writer(failed, {"t"});
    for (int r = 0; r < 20000; ++r) {
      const double row[1] = {r * 1.0};
      writer.Row(row);
    }
    throw std::runtime_error("the producer failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(std::filesystem::exists(failed));
  EXPECT_FALSE(std::filesystem::exists(failed + ".tmp." + std::to_string(getpid())));
}

TEST(CsvWriter, ColumnsMustMatchTheHeader) {
  EXPECT_THROW(FormatCsv({"t", "z"}, {{0.0}}), std::logic_error);
  EXPECT_THROW(FormatCsv({"t", "z"}, {{0.0}, {0.0, 1.0}}), std::logic_error);
}

}  // namespace
}  // namespace maglev
