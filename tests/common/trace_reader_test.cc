// The one trace reader on files written the way DAQs and spreadsheets write them: every
// accepted dialect gives the canonical file's trace (times, input samples, channel rows and
// values) to 1e-12 relative; every rejected input is an InputError naming the file, the line
// or column, and what is wrong; gaps and implausible spans are caught before any simulation.
#include "io/trace_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <sstream>

#include "common/errors.h"
#include "ring/ring_rig.h"
#include "common/trace_expectations.h"
#include "test_support.h"

namespace maglev {
namespace {

using testing::ExpectInputError;
using testing::ExpectSameTrace;
using testing::TempDir;

const RigDescription& Ring() {
  static const RigDescription d = RingRigEntry().description;
  return d;
}

// A canonical ring trace: 5 kHz rows over 40 ms, v and i1 on every row, a z frame every 5
// rows (the other z cells empty). `cell(k, c)` writes column c (0 t, 1 v, 2 i1, 3 z) of row k,
// "" for a missing value.
struct Row {
  double t, v, i1, z;
  bool has_z;
};
std::vector<Row> Rows() {
  std::vector<Row> rows;
  for (int k = 0; k < 200; ++k) {
    const double t = 3.2 + k / 5000.0;  // a trigger offset
    rows.push_back({t, 170.0 * std::sin(377.0 * t), 12.5 * std::cos(377.0 * t + 0.3),
                    1e-3 * k / 200.0 + 0.0123, k % 5 == 0});
  }
  return rows;
}

std::string Write(const TempDir& dir, const std::string& name, const std::string& header,
                  const std::function<std::string(const Row&)>& line, const std::string& eol = "\n") {
  std::string text = header + eol;
  for (const Row& r : Rows()) text += line(r) + eol;
  return dir.File(name, text);
}

std::string Num(double x, double scale = 1.0, bool comma = false) {
  std::ostringstream os;
  os.precision(17);
  os << x * scale;
  std::string s = os.str();
  if (comma)
    for (char& c : s)
      if (c == '.') c = ',';
  return s;
}

TEST(TraceReader, EveryAcceptedDialectGivesTheCanonicalTrace) {
  TempDir dir;
  const TraceData canonical = ReadTrace(
      Write(dir, "canonical.csv", "t,v,i1,z", [](const Row& r) {
        return Num(r.t) + "," + Num(r.v) + "," + Num(r.i1) + "," + (r.has_z ? Num(r.z) : "");
      }),
      Ring());
  struct Case {
    std::string name, header;
    std::function<std::string(const Row&)> line;
    TraceFormat format;
    std::string eol;
  };
  std::vector<Case> cases(5);
  cases[0] = {"semicolon_decimal_comma.csv", "t;v;i1;z", [](const Row& r) {
                return Num(r.t, 1, true) + ";" + Num(r.v, 1, true) + ";" + Num(r.i1, 1, true) + ";" +
                       (r.has_z ? Num(r.z, 1, true) : "");
              }, TraceFormat(), "\n"};
  cases[0].format.dialect.decimal_comma = true;
  cases[1] = {"tab.csv", "t\tv\ti1\tz", [](const Row& r) {
                return Num(r.t) + "\t" + Num(r.v) + "\t" + Num(r.i1) + "\t" + (r.has_z ? Num(r.z) : "");
              }, TraceFormat(), "\n"};
  cases[2] = {"bom_crlf_quoted.csv", "\xEF\xBB\xBF\"t\",\"v\",\"i1\",\"z\"", [](const Row& r) {
                return Num(r.t) + "," + Num(r.v) + "," + Num(r.i1) + "," + (r.has_z ? Num(r.z) : "NaN");
              }, TraceFormat(), "\r\n"};
  cases[3] = {"units_and_case.csv", "T [ms],V,I1 (mA),Z [mm],extra", [](const Row& r) {
                return Num(r.t, 1e3) + "," + Num(r.v) + "," + Num(r.i1, 1e3) + "," +
                       (r.has_z ? Num(r.z, 1e3) : "-") + ",7";
              }, TraceFormat(), "\n"};
  cases[4] = {"mapped.csv", "Time,U,I_coil,height", [](const Row& r) {
                return Num(r.t, 1e3) + "," + Num(r.v) + "," + Num(r.i1) + "," + (r.has_z ? Num(r.z, 1e3) : "NA");
              }, TraceFormat(), "\n"};
  cases[4].format.columns = ParseColumnSources("t=Time:ms,i1=I_coil,z=height:mm,v=U");
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ExpectSameTrace(ReadTrace(Write(dir, c.name, c.header, c.line, c.eol), Ring(), c.format), canonical);
  }
}

TEST(TraceReader, TheBundledDialectExamplesReadAsTheirCanonicalFile) {
  // datasets/thomson_ring/traces/dialects/ (make_dialects.py): the same 850 rows in each
  // dialect of docs/file_formats.md, each read with the options its header comment names.
  const std::string dir = testing::SourcePath("datasets/thomson_ring/traces/dialects/");
  const TraceData canonical = ReadTrace(dir + "canonical.csv", Ring());
  TraceFormat comma, plain, mapped;
  comma.dialect.decimal_comma = true;
  mapped.columns = ParseColumnSources("t=Zeit:ms,v=Spannung,i1=I_coil,z=hoehe:mm");
  const std::pair<const char*, const TraceFormat*> files[] = {
      {"semicolon_decimal_comma.csv", &comma}, {"tab.csv", &plain}, {"units.csv", &plain},
      {"mapped.csv", &mapped}};
  for (const auto& [name, format] : files) {
    SCOPED_TRACE(name);
    ExpectSameTrace(ReadTrace(dir + name, Ring(), *format), canonical);
  }
}

TEST(TraceReader, PreTriggerRowsAreDroppedAtTheSwitchOn) {
  // 50 ms of pre-trigger rows (v and i1 at the DAQ's noise, ~0.05 V and 2 mA; z frames at rest)
  // before a supply switched on at its peak at t = 3.2 s. Given --switch-on 3.2, the trace
  // equals the file without those rows counted from 3.2 s (to 1e-12, with a row added at
  // t = 0 where the file had the switch-on between rows); `auto` finds the switch-on within
  // one sample (0.2 ms) from v.
  TempDir dir;
  auto row = [](int k) {
    const double t = 3.2 + k / 5000.0;
    const bool on = k >= 0;
    const double noise = 0.05 * std::sin(1e3 * k);  // deterministic "noise"
    return Num(t) + "," + Num(on ? 170.0 * std::cos(377.0 * (t - 3.2)) : noise) + "," +
           Num(on ? 12.5 * std::sin(377.0 * (t - 3.2)) : 0.04 * noise) + "," + (k % 5 == 0 ? Num(0.0123) : "");
  };
  std::string with = "t,v,i1,z\n", without = with;
  for (int k = -250; k < 200; ++k) with += row(k) + "\n";
  for (int k = 0; k < 200; ++k) without += row(k) + "\n";
  TraceFormat at;
  at.switch_on = 3.2;
  const TraceData a = ReadTrace(dir.File("pre_trigger.csv", with), Ring(), at);
  const TraceData b = ReadTrace(dir.File("from_switch_on.csv", without), Ring(), at);
  ExpectSameTrace(a, b);
  EXPECT_NEAR(a.t.front(), 0.0, 1e-12);
  EXPECT_EQ(a.channels[0].values.size(), 200u);
  TraceFormat detect;
  detect.switch_on = std::nan("");
  const TraceData c = ReadTrace(dir.File("pre_trigger.csv", with), Ring(), detect);
  std::string from;
  TraceData raw = ReadTrace(dir.File("pre_trigger.csv", with), Ring());
  EXPECT_NEAR(SwitchOnTime(raw, &from), 3.2, 2e-4 + 1e-12);
  EXPECT_EQ(from, "the input");
  EXPECT_EQ(c.channels[0].values.size(), 201u);  // the last quiet row is kept, as the model's start
  // A switch-on outside the trace is refused, naming the file.
  at.switch_on = 9.0;
  try {
    ReadTrace(dir.File("pre_trigger.csv", with), Ring(), at);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pre_trigger.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("switch-on"), std::string::npos) << e.what();
  }
}

std::string Canonical(const Row& r) {
  return Num(r.t) + "," + Num(r.v) + "," + Num(r.i1) + "," + (r.has_z ? Num(r.z) : "");
}

TEST(TraceReader, RejectedInputsNameFileLineAndColumn) {
  TempDir dir;
  // A 10 ms dropout (rows 100-149 missing: 51 intervals of 0.2 ms between the rows on lines
  // 101 and 102): names the lines around it and --bridge-gaps.
  std::string text = "t,v,i1,z\n";
  const std::vector<Row> rows = Rows();
  for (size_t k = 0; k < rows.size(); ++k)
    if (k < 100 || k >= 150) text += Canonical(rows[k]) + "\n";
  const std::string gap = dir.File("gap.csv", text);
  ExpectInputError([&] { ReadTrace(gap, Ring()); }, {gap + ":101-102", "a gap of 0.0102 s", "51 times", "--bridge-gaps"});
  TraceFormat bridge;
  bridge.bridge_gaps = true;
  const TraceData bridged = ReadTrace(gap, Ring(), bridge);
  EXPECT_EQ(bridged.t.size(), 150u);  // 200 rows less the 50 missing
  EXPECT_NE(bridged.notes.back().find("interpolated across it"), std::string::npos) << bridged.notes.back();

  // Time in ms under a plain `t`: the span is implausible, and the message says which unit.
  const std::string ms = Write(dir, "ms.csv", "t,v,i1,z", [](const Row& r) {
    return Num(r.t, 1e3 * 100) + "," + Num(r.v) + "," + Num(r.i1) + "," + (r.has_z ? Num(r.z) : "");
  });
  ExpectInputError([&] { ReadTrace(ms, Ring()); }, {ms, "spans", "t [ms]", "--force"});

  // A duplicated timestamp; a unit that does not fit its channel; an unknown unit.
  const std::string dup = dir.File("dup.csv", "t,v,i1\n0,1,1\n0.001,1,1\n0.001,1,1\n");
  ExpectInputError([&] { ReadTrace(dup, Ring()); }, {dup + ":4", "duplicated timestamp"});
  const std::string wrong_unit = Write(dir, "wrong_unit.csv", "t,v,i1,z [ms]", Canonical);
  ExpectInputError([&] { ReadTrace(wrong_unit, Ring()); }, {"'z [ms]'", "is in s", "channel z is in m"});
  const std::string furlong = Write(dir, "furlong.csv", "t,v,i1,z [furlong]", Canonical);
  ExpectInputError([&] { ReadTrace(furlong, Ring()); }, {furlong + ":1", "unknown unit 'furlong'"});

  // No t (the columns found are listed); no channel; another rig's column.
  const std::string no_t = Write(dir, "no_t.csv", "time [s],v,i1,z", Canonical);
  ExpectInputError([&] { ReadTrace(no_t, Ring()); }, {"missing column 't'", "found: time [s], v, i1, z"});
  const std::string lc = Write(dir, "lc.csv", "t,v,i1,e", Canonical);
  ExpectInputError([&] { ReadTrace(lc, Ring()); }, {"'e' is a tuned_lc channel"});

  // --columns naming a header the file lacks, or a column the rig lacks.
  TraceFormat f;
  f.columns = ParseColumnSources("t=Zeit:ms");
  ExpectInputError([&] { ReadTrace(no_t, Ring(), f); }, {"--columns t=Zeit", "no column 'Zeit'"});
  ExpectInputError([] { ParseColumnSources("q=x,t=Time:furlong"); }, {"unknown unit 'furlong'"});
  f.columns = ParseColumnSources("q=i1");
  ExpectInputError([&] { ReadTrace(no_t, Ring(), f); }, {"'q' is not a column of the thomson_ring rig"});
}

}  // namespace
}  // namespace maglev
