// Files as labs write them (docs/file_formats.md, "Traces as labs write them"): each example of
// datasets/dialects read with the options its command line gives yields canonical.csv's trace
// (times, input samples, channel rows and values) to 1e-12 relative; the .mat files also as the
// committed libmatio generator writes them now; and every case of the issue-28 user study is
// read right or refused with a message naming the file (line, column) and the option that
// reads it. Expectations: canonical.csv (the same samples, written plainly by make_dialects.py).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <sstream>

#include "ball_levitator/ball_rig.h"
#include "common/errors.h"
#include "common/mat_dialects.h"
#include "io/trace_reader.h"
#include "ring/ring_model.h"
#include "ring/ring_rig.h"
#include "common/trace_expectations.h"
#include "test_support.h"

namespace maglev {
namespace {

using testing::SourcePath;
using testing::ExpectInputError;
using testing::ExpectSameTrace;
using testing::TempDir;

const RigDescription& Ball() {
  static const RigDescription d = BallRigEntry().description;
  return d;
}
const RigDescription& Ring() {
  static const RigDescription d = RingRigEntry().description;
  return d;
}

std::string Dialect(const std::string& name) { return SourcePath("datasets/dialects/" + name); }

TraceFormat Columns(const std::string& spec) {
  TraceFormat f;
  f.columns = ParseColumnSources(spec);
  return f;
}

struct DialectCase {
  std::string file;
  TraceFormat format;
};

std::vector<DialectCase> TextDialects() {
  std::vector<DialectCase> cases;
  cases.push_back({"headerless_latin1_100hz.txt", Columns("t=1,r=2,y=3,u=4,i=5")});
  DialectCase declared{"headerless_latin1_100hz.txt", Columns("t=1,r=2,y=3,u=4,i=5")};
  declared.format.dialect.no_header = true;
  declared.format.dialect.encoding = TextEncoding::kLatin1;
  cases.push_back(declared);
  cases.push_back({"units_row.csv", Columns("t=Time,r=Reference,y=Sensor,u=Control,i=Current")});
  cases.push_back({"iso_time.csv", Columns("t=timestamp")});
  cases.push_back({"time_us.csv", Columns("t=time_us:us")});
  cases.push_back({"thousands.csv", {}});
  DialectCase european{"european.csv", {}};
  european.format.dialect.decimal_comma = true;
  cases.push_back(european);
  cases.push_back({"trailing_empty.csv", {}});
  cases.push_back({"paren_header.csv", Columns("t=Time (ms):ms")});
  cases.push_back({"utf16.txt", {}});
  cases.push_back({"labview.lvm", Columns("r=Reference,y=Sensor,u=Control,i=Current")});
  cases.push_back({"labview_segments.lvm#1", Columns("r=Reference,y=Sensor,u=Control,i=Current")});
  cases.push_back({"labview_segments.lvm#2", Columns("r=Reference,y=Sensor,u=Control,i=Current")});
  return cases;
}

TEST(Dialects, EveryBundledDialectGivesTheCanonicalTrace) {
  const TraceData canonical = ReadTrace(Dialect("canonical.csv"), Ball());
  ASSERT_EQ(canonical.t.size(), 251u);  // 2.5 s at 100 Hz
  for (const DialectCase& c : TextDialects()) {
    SCOPED_TRACE(c.file);
    ExpectSameTrace(ReadTrace(Dialect(c.file), Ball(), c.format), canonical);
  }
  // The Latin-1 log is detected as such (a note), its comment lines skipped.
  const TraceData latin = ReadTrace(Dialect("headerless_latin1_100hz.txt"), Ball(), Columns("t=1,r=2,y=3,u=4,i=5"));
  bool noted = false;
  for (const std::string& n : latin.notes) noted = noted || n.find("read as Latin-1") != std::string::npos;
  EXPECT_TRUE(noted);
  // A LabVIEW file of two segments is two traces; a trace's outputs are named by its segment.
  EXPECT_EQ(ExpandTrace(Dialect("labview_segments.lvm")),
            (std::vector<std::string>{Dialect("labview_segments.lvm#1"), Dialect("labview_segments.lvm#2")}));
  EXPECT_EQ(TraceStem(Dialect("labview_segments.lvm#2")), "labview_segments_2");
  ExpectInputError([&] { ReadTrace(Dialect("labview_segments.lvm"), Ball(), Columns("r=Reference,y=Sensor,u=Control,i=Current")); },
                   {"labview_segments.lvm", "2 segments", "#2"});
  ExpectInputError([&] { ReadTrace(Dialect("labview_segments.lvm#3"), Ball()); }, {"no segment 3", "has 2"});
}

// The .mat files as committed and as the generator writes them now (v4, v5 compressed, v7.3).
TEST(Dialects, MatFilesGiveTheCanonicalTrace) {
  const TraceData canonical = ReadTrace(Dialect("canonical.csv"), Ball());
  TempDir dir;
  const std::vector<std::string> fresh = testing::WriteMatDialects(Dialect("canonical.csv"), dir.path());
  ASSERT_EQ(fresh.size(), 3u);
  TraceFormat matrix = Columns("r=result[1]:mm,y=result[2],u=result[3],i=result[4]:mA");
  matrix.sample_time = 0.01;
  const TraceFormat fields = Columns("t=data.t,r=data.r,y=data.y,u=data.u,i=data.i");
  for (const std::string& folder : {Dialect(""), dir.path() + "/"}) {
    SCOPED_TRACE(folder);
    ExpectSameTrace(ReadTrace(folder + "ball_vectors_v4.mat", Ball()), canonical);
    ExpectSameTrace(ReadTrace(folder + "ball_matrix_v5.mat", Ball(), matrix), canonical);
    ExpectSameTrace(ReadTrace(folder + "ball_struct_v73.mat", Ball(), fields), canonical);
  }
  // The same checks and messages as CSV: a missing mapping lists the variables found; no time.
  ExpectInputError([&] { ReadTrace(Dialect("ball_matrix_v5.mat"), Ball()); },
                   {"ball_matrix_v5.mat", "missing column 't'", "result[1], result[2]", "--sample-time"});
  TraceFormat wrong_unit = matrix;
  wrong_unit.columns = ParseColumnSources("r=result[1],y=result[2],u=result[3],i=result[4]:mA");
  ExpectInputError([&] { ReadTrace(Dialect("ball_matrix_v5.mat"), Ball(), wrong_unit); },
                   {"ball_matrix_v5.mat: row 1: column 'result[1]' (r)", "physical range", "give --columns r=result[1]:mm"});
  TempDir bad;
  ExpectInputError([&] { ReadTrace(bad.File("broken.mat", "MATLAB 5.0 MAT-file, broken"), Ball()); }, {"broken.mat"});
}

// A ring experiment in two files, each on its own clock: the camera's z rows, 0.3 s later on its
// clock, join the DAQ's rows; its channels form the clock "ring_camera".
TEST(Dialects, TwoFilesOfOneExperimentJoinOnTheirClocks) {
  const TraceData canonical = ReadTrace(SourcePath("datasets/thomson_ring/traces/dialects/canonical.csv"), Ring());
  TraceFormat f;
  f.clocks["ring_camera"] = 0.3;
  const TraceData two = ReadTrace(Dialect("ring_daq.csv") + "+" + Dialect("ring_camera.csv"), Ring(), f);
  ASSERT_EQ(two.channels.size(), 2u);
  EXPECT_EQ(two.clocks.at("ring_camera"), std::vector<std::string>{"z"});
  const MeasuredChannel &i1 = two.channels[0], &z = two.channels[1], &cz = canonical.channels[1];
  ASSERT_EQ(i1.name, "i1");
  ASSERT_EQ(z.values.size(), cz.values.size());
  for (size_t k = 0; k < z.values.size(); ++k) {
    EXPECT_EQ(z.values[k], cz.values[k]);
    EXPECT_NEAR(two.t[z.rows[k]] - 0.3, canonical.t[cz.rows[k]], 1e-12) << k;  // on the camera's clock
  }
  for (size_t k = 0; k < i1.values.size(); ++k) EXPECT_EQ(two.t[i1.rows[k]], canonical.t[canonical.channels[0].rows[k]]);
  EXPECT_EQ(TraceFiles(Dialect("ring_daq.csv") + "+" + Dialect("ring_camera.csv")),
            (std::vector<std::string>{Dialect("ring_daq.csv"), Dialect("ring_camera.csv")}));
  // Without the offset, the camera's frames lie past the DAQ's end: refused, naming the option.
  ExpectInputError([&] { ReadTrace(Dialect("ring_daq.csv") + "+" + Dialect("ring_camera.csv"), Ring()); },
                   {"ring_camera.csv", "too few", "--sensors ring_camera.clock="});
}

std::string Lines(std::initializer_list<std::string> lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

// The ring's canonical trace written by `row` for each of its 850 rows under `header`.
std::string RingFile(const TempDir& dir, const std::string& name, const std::string& header,
                     const std::function<std::string(double t, double v, double i1, const std::string& z)>& row) {
  const CsvTable c = ReadCsv(SourcePath("datasets/thomson_ring/traces/dialects/canonical.csv"));
  std::string text = header + "\n";
  for (size_t r = 0; r < c.rows(); ++r) {
    std::ostringstream z;
    z.precision(17);
    if (c.present[3][r]) z << c.columns[3][r];
    text += row(c.columns[0][r], c.columns[1][r], c.columns[2][r], z.str()) + "\n";
  }
  return dir.File(name, text);
}

std::string Num(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

// The issue-28 user study, case by case: read right, or refused with a message naming the file
// (and line or column) and the option that reads it; none read as a wrong trace.
TEST(Dialects, UserStudyCatalogue) {
  TempDir dir;
  const TraceData ring = ReadTrace(SourcePath("datasets/thomson_ring/traces/dialects/canonical.csv"), Ring());
  const TraceData ball = ReadTrace(Dialect("canonical.csv"), Ball());
  // 1. An Excel export with a units row: without a mapping, refused naming the time column's
  //    mapping (was: "not a number: 's'"); with it, read right.
  ExpectInputError([&] { ReadTrace(Dialect("units_row.csv"), Ball()); },
                   {"units_row.csv", "missing column 't'", "--columns t=Time"});
  // 2. LabVIEW .lvm: read right (above); with its channels unmapped, refused naming --columns.
  ExpectInputError([&] { ReadTrace(Dialect("labview.lvm"), Ball()); },
                   {"labview.lvm", "no measured channel", "Reference, Sensor", "--columns y="});
  // 3. ISO-8601 timestamps and a time_us column: refused naming the mapping, then read right.
  ExpectInputError([&] { ReadTrace(Dialect("iso_time.csv"), Ball()); }, {"iso_time.csv", "--columns t=timestamp"});
  ExpectInputError([&] { ReadTrace(Dialect("time_us.csv"), Ball()); }, {"time_us.csv", "--columns t=time_us"});
  ExpectInputError([&] { ReadTrace(Dialect("time_us.csv"), Ball(), Columns("t=time_us")); },
                   {"time_us.csv", "spans", "if t is in us", "--columns t=time_us:us"});
  // 4. Trailing empty columns and thousands separators: read right (above). An ambiguous 1,234
  //    names both readings; a European 1.234,5 without --decimal-comma names it.
  const std::string ambiguous = dir.File("ambiguous.csv", Lines({"t;r;y;u;i", "0;0.006;2;1;1,234"}));
  ExpectInputError([&] { ReadTrace(ambiguous, Ball()); },
                   {ambiguous + ":2", "'i'", "--thousands-separator comma", "--decimal-comma"});
  ExpectInputError([&] { ReadTrace(Dialect("european.csv"), Ball()); }, {"european.csv:2", "--decimal-comma"});
  const std::string english_comma = dir.File("english.csv", Lines({"t;r;y;u;i", "0;0.006;2;1;1,234.5"}));
  TraceFormat comma;
  comma.dialect.decimal_comma = true;
  ExpectInputError([&] { ReadTrace(english_comma, Ball(), comma); }, {english_comma + ":2", "decimal point"});
  // 5. "t=Time (ms):ms": read right (above).
  // 6. The camera file alone: refused by the reader for a rig that needs its input (the ball)
  //    and by the ring's preparation, each naming the merge --trace daq.csv+camera.csv.
  const std::string camera_only = dir.File("camera.csv", [] {
    std::string s = "t,y\n";
    for (int k = 0; k < 30; ++k) s += std::to_string(k * 0.01) + ",2\n";
    return s;
  }());
  ExpectInputError([&] { ReadTrace(camera_only, Ball()); }, {"camera.csv", "no column 'r'", "--trace daq.csv+"});
  {
    RingRig rig(LoadRingModel(SourcePath("datasets/thomson_ring/maximov2020.toml")));
    TraceData camera = ring;
    camera.input = nullptr;
    std::vector<TraceData> traces = {camera};
    std::vector<std::string> notes;
    ExpectInputError([&] { rig.Prepare(traces, 1e-6, &notes); }, {"no supply column 'v'", "--trace daq.csv+"});
  }
  // 7. z in mm and i1 in mA under plain headers: refused with the unit that reads them (was:
  //    z.offset = 171.6 m, exit 0).
  const std::string z_mm = RingFile(dir, "z_mm.csv", "t,v,i1,z", [](double t, double v, double i1, const std::string& z) {
    return Num(t) + "," + Num(v) + "," + Num(i1) + "," + (z.empty() ? "" : Num(std::stod(z) * 1e3));
  });
  ExpectInputError([&] { ReadTrace(z_mm, Ring()); }, {z_mm + ":", "column 'z'", "label its header 'z [mm]'", "--columns z=z:mm"});
  const std::string i_ma = RingFile(dir, "i_ma.csv", "t,v,i1,z", [](double t, double v, double i1, const std::string& z) {
    return Num(t) + "," + Num(v) + "," + Num(i1 * 1e3) + "," + z;
  });
  ExpectInputError([&] { ReadTrace(i_ma, Ring()); }, {i_ma + ":", "'i1'", "'i1 [mA]'", "--columns i1=i1:mA"});
  const std::string i_ball = dir.File("i_ball.csv", [&] {
    std::string s = "t,r,y,u,i\n";
    for (size_t k = 0; k < ball.t.size(); ++k)
      s += Num(ball.t[k]) + "," + Num(ball.input->v[k]) + ",2,1," + Num(ball.channels[2].values[k] * 1e3) + "\n";
    return s;
  }());
  ExpectInputError([&] { ReadTrace(i_ball, Ball()); }, {i_ball + ":2", "'i'", "--columns i=i:mA"});
  // 8. A headerless file: refused naming the mapping by position, then read right (above).
  ExpectInputError([&] { ReadTrace(Dialect("headerless_latin1_100hz.txt"), Ball()); },
                   {"headerless_latin1_100hz.txt", "no header row", "--columns t=1,r=2,y=3,u=4,i=5"});
  // 9. A Latin-1 file declared UTF-8: refused naming the line and --encoding latin-1.
  TraceFormat utf8 = Columns("t=1,r=2,y=3,u=4,i=5");
  utf8.dialect.encoding = TextEncoding::kUtf8;
  ExpectInputError([&] { ReadTrace(Dialect("headerless_latin1_100hz.txt"), Ball(), utf8); },
                   {"headerless_latin1_100hz.txt:2", "not UTF-8", "--encoding latin-1"});
  // 10. A unit the header gives that the reader does not know: replaced by --columns.
  const std::string sec = RingFile(dir, "sec.csv", "Time (sec),v,i1,z", [](double t, double v, double i1, const std::string& z) {
    return Num(t) + "," + Num(v) + "," + Num(i1) + "," + z;
  });
  ExpectInputError([&] { ReadTrace(sec, Ring(), Columns("t=Time")); }, {sec + ":1", "unknown unit 'sec'", "--columns"});
  ExpectSameTrace(ReadTrace(sec, Ring(), Columns("t=Time (sec):s")), ring);
}

TEST(Dialects, ColumnGrammar) {
  // Expectations: the grammar of ParseColumnSources (trace_reader.h).
  const auto s = ParseColumnSources("t=Time (ms):ms,z=\"a,b: c\":mm,i1=Zeit: Messung,v=3,y=result[2]:V");
  EXPECT_EQ(s.at("t").header, "Time (ms)");
  EXPECT_EQ(s.at("t").unit, "ms");
  EXPECT_EQ(s.at("z").header, "a,b: c");
  EXPECT_EQ(s.at("z").unit, "mm");
  EXPECT_EQ(s.at("i1").header, "Zeit: Messung");
  EXPECT_EQ(s.at("i1").unit, "");
  EXPECT_EQ(s.at("v").header, "3");
  EXPECT_EQ(s.at("y").header, "result[2]");
  ExpectInputError([] { ParseColumnSources("t=\"Time:ms"); }, {"not closed"});
  // A position past the columns (or past any count) is a missing column, not a crash.
  ExpectInputError([] { ReadTrace(Dialect("canonical.csv"), Ball(), Columns("t=99999999999999999999999")); },
                   {"no column '99999999999999999999999'"});
  ExpectInputError([] { ParseColumnSources("t=Time:msec"); }, {"unknown unit 'msec'", "quoted"});
}

}  // namespace
}  // namespace maglev
