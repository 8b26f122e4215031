#include "io/trace_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "common/command_line.h"
#include "common/errors.h"
#include "io/csv.h"
#include "io/lvm_file.h"
#include "io/mat_file.h"
#include "io/units.h"
#include "rig/registry.h"
#include "signal/noise_estimate.h"

namespace maglev {
namespace {

bool SameName(const std::string& a, const std::string& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

// Whether `name` is one of the rig's columns (ignoring case, as CsvTable::Find).
bool IsColumnOf(const RigDescription& rig, const std::string& name) {
  if (SameName(name, rig.input)) return true;
  return std::any_of(rig.outputs.begin(), rig.outputs.end(),
                     [&](const OutputInfo& o) { return SameName(o.name, name); });
}

// The registered rig other than `rig` that has column `name`, if any.
const RigDescription* OtherRigWithColumn(const RigDescription& rig, const std::string& name) {
  for (const RigEntry& e : RegisteredRigs())
    if (e.description.system != rig.system && IsColumnOf(e.description, name))
      return &e.description;
  return nullptr;
}

// The unit text of a header as written: "Time (ms)" → "ms"; "" if none.
std::string HeaderUnitText(const std::string& header) {
  if (header.size() < 2) return "";
  const char close = header.back();
  const char open = close == ']' ? '[' : close == ')' ? '(' : '\0';
  const size_t at = open ? header.rfind(open) : std::string::npos;
  if (at == std::string::npos || at == 0) return "";
  std::string u = header.substr(at + 1, header.size() - at - 2);
  while (!u.empty() && u.front() == ' ') u.erase(0, 1);
  while (!u.empty() && u.back() == ' ') u.pop_back();
  return u;
}

// `header` as a --columns source, quoted where the grammar needs it.
std::string AsSource(const std::string& header) {
  const bool quote = header.find_first_of(",:\"") != std::string::npos;
  return quote ? "\"" + header + "\"" : header;
}

std::string RigColumns(const RigDescription& rig) {
  std::string known = "t, " + rig.input;
  for (const OutputInfo& o : rig.outputs)
    if (o.measurable) known += ", " + o.name;
  return known;
}

// Renames and rescales the columns that --columns maps to the rig's columns. With several files
// (`merged`) a source a file lacks is looked for in the others (`used` gets those found).
void ApplyColumnSources(CsvTable& table, const RigDescription& rig,
                        const std::map<std::string, ColumnSource>& sources, bool merged,
                        std::set<std::string>* used) {
  std::vector<std::pair<std::string, size_t>> mapped;
  for (const auto& [column, source] : sources) {
    if (column != "t" && !IsColumnOf(rig, column))
      throw InputError("--columns: '" + column + "' is not a column of the " + rig.system + " rig (" +
                       RigColumns(rig) + ")");
    const auto c = table.Find(source.header);
    if (!c) {
      if (merged) continue;
      std::string why = table.file + ": --columns " + column + "=" + source.header + ": no column '" + source.header +
                        "' (the columns found: " + table.ColumnList() + ")";
      if (table.headerless) why += "; the file has no header row: map its columns by position, " + column + "=<n>";
      throw InputError(why);
    }
    used->insert(column);
    mapped.emplace_back(column, *c);
  }
  for (const auto& [column, c] : mapped) {
    const ColumnSource& source = sources.at(column);
    if (const auto other = table.Find(column); other && *other != c && !table.names[*other].empty() &&
        std::none_of(mapped.begin(), mapped.end(), [&](const auto& m) { return m.second == *other; }))
      throw InputError(table.file + ": --columns maps '" + table.headers[c] + "' to " + column +
                       ", but the file has a column '" + table.headers[*other] + "' too");
    table.names[c] = column;
    if (source.unit.empty()) continue;
    const std::optional<UnitScale> scale = ParseUnit(source.unit);  // checked by ParseColumnSources
    if (table.epoch_ns[c])
      throw InputError(table.file + ": column '" + table.headers[c] + "' holds date-times (seconds from its first "
                       "row); --columns " + column + "=" + source.header + ":" + source.unit + " gives it a unit");
    if (!table.units[c].empty()) {
      const std::optional<UnitScale> own = ParseUnit(HeaderUnitText(table.headers[c]));
      if (own && own->si == scale->si && own->factor == scale->factor) continue;  // the same unit twice
      throw InputError(table.file + ": column '" + table.headers[c] + "' has its unit in the header; "
                       "--columns " + column + "=" + source.header + ":" + source.unit + " gives another");
    }
    table.unit_errors[c].clear();  // the header's unknown unit is replaced
    table.Rescale(c, scale->factor, scale->si);
  }
}

// InputError if column `c` carries a unit other than `si` (its values are then not `what`), or
// a header unit the reader does not know.
void RequireUnit(const CsvTable& table, size_t c, const std::string& si, const std::string& what) {
  if (!table.unit_errors[c].empty()) throw InputError(table.unit_errors[c]);
  if (table.units[c].empty() || table.units[c] == si) return;
  throw InputError(table.file + ": column '" + table.headers[c] + "' is in " + table.units[c] +
                   ", but " + what + " is in " + si);
}

// " label its header 'z [mm]' or give --columns z=<header>:mm": how to read column `c` as `name`
// in the unit `prefix`+`si`.
std::string UnitHint(const CsvTable& table, size_t c, const std::string& name, const std::string& unit) {
  std::string hint = "give --columns " + name + "=" + AsSource(table.headers[c]) + ":" + unit;
  if (table.row_word.empty() && !table.headerless) hint = "label its header '" + name + " [" + unit + "]' or " + hint;
  return hint;
}

// The prefixed unit whose values, read in SI, are 10^3k too large for the range: "mm" for a z
// of 129 read as m; "" if no factor 10^3 to 10^9 brings the largest |value| within it.
std::string SmallerUnit(double largest, double bound, const std::string& si) {
  const std::pair<double, const char*> prefixes[] = {{1e3, "m"}, {1e6, "u"}, {1e9, "n"}};
  if (si.find('/') != std::string::npos) {  // m/s → mm/s
    for (const auto& [f, p] : prefixes)
      if (largest / f <= bound) return p + si;
    return "";
  }
  for (const auto& [f, p] : prefixes)
    if (largest / f <= bound) return p + si;
  return "";
}

// Gaps in the time base, an interval above 10× the median: InputError naming the lines if the
// trace has the input and `bridge` is false, else a note. A span longer than the rig's: refused
// (unless forced) with the unit that would make it plausible.
void CheckTimeBase(const CsvTable& table, size_t tc, const RigDescription& rig, bool has_input,
                   const TraceFormat& format, std::vector<std::string>* notes) {
  const std::vector<double>& t = table.columns[tc];
  if (t.size() < 3) return;
  const double typical = MedianInterval(t);
  size_t gaps = 0, first = 0;
  for (size_t r = 0; r + 1 < t.size(); ++r)
    if (t[r + 1] - t[r] > 10.0 * typical && gaps++ == 0) first = r;
  const double span = t.back() - t.front();
  if (span > rig.max_span && !format.force) {
    std::ostringstream os;
    os << table.file << ": t spans " << span << " s, longer than a plausible " << rig.system
       << " experiment (" << rig.max_span << " s)";
    const std::string unit = SmallerUnit(span, rig.max_span, "s");
    if (table.units[tc].empty() && !table.epoch_ns[tc] && !unit.empty())
      os << "; if t is in " << unit << ", " << UnitHint(table, tc, "t", unit);
    os << "; give --force to fit it as it is";
    throw InputError(os.str());
  }
  if (gaps == 0) return;
  std::ostringstream os;
  os.precision(4);
  const double gap = t[first + 1] - t[first];
  os << table.file << ":" << table.lines[first] << "-" << table.lines[first + 1] << ": a gap of "
     << gap << " s in t (" << gap / typical << " times the typical interval "
     << typical << " s)";
  if (gaps > 1) os << " and " << gaps - 1 << " more";
  os << ": rows are missing (a DAQ dropout?)";
  if (has_input && !format.bridge_gaps) {
    os << "; the input " << rig.input << " is unknown across it: cut the trace there, or give "
       << "--bridge-gaps to interpolate " << rig.input << " across it (residuals are then only "
       << "where measured)";
    throw InputError(os.str());
  }
  os << (has_input ? "; the input is interpolated across it (--bridge-gaps)" : "")
     << "; residuals only where measured";
  notes->push_back(os.str());
}

// No lab channel of these rigs reaches 1e9 in SI units (V, A, m, m/s): a larger value is a
// corrupt cell or a wrong unit, and its squares overflow the fit's cost.
constexpr double kMaxPlausibleMagnitude = 1e9;

// InputError naming the line of the first value of column `c` outside `range` (the channel's
// physical range, within ±kMaxPlausibleMagnitude), with the unit that reads it where a factor
// 10^3..10^9 brings every value within it.
void RequirePlausible(const CsvTable& table, size_t c, const std::string& name, const std::string& si,
                      std::pair<double, double> range) {
  range.first = std::max(range.first, -kMaxPlausibleMagnitude);
  range.second = std::min(range.second, kMaxPlausibleMagnitude);
  double largest = 0.0;
  size_t first = table.rows();
  for (size_t r = 0; r < table.rows(); ++r) {
    if (!table.present[c][r]) continue;
    const double v = table.columns[c][r];
    if ((v < range.first || v > range.second) && first == table.rows()) first = r;
    largest = std::max(largest, std::fabs(v));
  }
  if (first == table.rows()) return;
  std::ostringstream os;
  os << table.Where(first) << ": column '" << table.headers[c] << "' (" << name << "): value "
     << table.columns[c][first] << " " << si << " is outside the physical range of the channel [" << range.first
     << ", " << range.second << "] " << si;
  const double bound = std::min(std::fabs(range.first), std::fabs(range.second));
  const std::string unit = SmallerUnit(largest, bound, si);
  if (!unit.empty() && table.units[c].empty()) os << "; if " << name << " is in " << unit << ", " << UnitHint(table, c, name, unit);
  else if (!unit.empty()) os << "; is the unit in its header right? (in " << unit << " it would be plausible)";
  else os << " (a corrupt cell?)";
  throw InputError(os.str());
}

// The rig's OutputInfo for column `name` (its outputs, the input among them), or null.
const OutputInfo* InfoOf(const RigDescription& rig, const std::string& name) {
  for (const OutputInfo& o : rig.outputs)
    if (o.name == name) return &o;
  return nullptr;
}

std::vector<MeasuredChannel> ReadChannels(const CsvTable& table, const RigDescription& rig) {
  std::vector<MeasuredChannel> channels;
  for (size_t c = 0; c < rig.outputs.size(); ++c) {
    const OutputInfo& info = rig.outputs[c];
    const auto column = table.Find(info.name);
    if (!info.measurable || !column || table.names[*column].empty()) continue;
    RequireUnit(table, *column, info.unit, "channel " + info.name);
    RequirePlausible(table, *column, info.name, info.unit, info.range);
    MeasuredChannel ch;
    ch.name = info.name;
    ch.unit = info.unit;
    ch.output = c;
    for (size_t r = 0; r < table.rows(); ++r) {
      if (!table.present[*column][r]) continue;
      ch.rows.push_back(r);
      ch.values.push_back(table.columns[*column][r]);
    }
    if (ch.rows.size() < kMinChannelSamples) {
      std::ostringstream os;
      os << table.file << ": column '" << info.name << "' has " << ch.rows.size()
         << " samples, too few to fit and to estimate its noise (need at least "
         << kMinChannelSamples << ")";
      throw InputError(os.str());
    }
    channels.push_back(std::move(ch));
  }
  return channels;
}

// The rows of column `c` where it is given, against column `tc`; a natural cubic spline through
// them if `spline`. InputError naming the line where samples so large (near ±1.8e308) that the
// interpolant overflows begin.
std::shared_ptr<Waveform> InputSamples(const CsvTable& table, size_t tc, size_t c, bool spline,
                                       const OutputInfo* info = nullptr) {
  RequirePlausible(table, c, info ? info->name : table.headers[c], info ? info->unit : "",
                   info ? info->range : std::pair(-kMaxPlausibleMagnitude, kMaxPlausibleMagnitude));
  auto w = std::make_shared<Waveform>();
  w->source = table.file;
  std::vector<int> lines;
  for (size_t r = 0; r < table.rows(); ++r) {
    if (!table.present[c][r]) continue;
    w->t.push_back(table.columns[tc][r]);
    w->v.push_back(table.columns[c][r]);
    lines.push_back(table.lines[r]);
  }
  if (w->t.size() < 2)
    throw InputError(table.file + ": column '" + table.names[c] + "' has fewer than 2 samples");
  if (spline) w->FitCubicSpline();
  for (size_t k = 0; k + 1 < w->v.size(); ++k)
    if (!std::isfinite(w->v[k + 1] - w->v[k]) || (spline && !std::isfinite(w->curvature[k])))
      throw InputError(table.Where(static_cast<size_t>(std::find(table.lines.begin(), table.lines.end(), lines[k]) -
                                                       table.lines.begin())) +
                       ": column '" + table.names[c] + "': values too large to interpolate between this row and the next");
  return w;
}

}  // namespace

std::shared_ptr<Waveform> ReadInputWaveform(const std::string& path, const std::string& column) {
  const CsvTable table = ReadCsv(path);
  const size_t tc = table.Require("t"), c = table.Require(column);
  table.RequireStrictlyIncreasing(tc);
  return InputSamples(table, tc, c, false);
}

std::map<std::string, ColumnSource> ParseColumnSources(const std::string& spec) {
  std::map<std::string, ColumnSource> out;
  // Entries separated by ',' outside double quotes.
  std::vector<std::string> items;
  std::string item;
  bool quoted = false;
  for (char ch : spec) {
    if (ch == '"') quoted = !quoted;
    if (ch == ',' && !quoted) {
      items.push_back(item);
      item.clear();
    } else {
      item += ch;
    }
  }
  if (quoted) throw InputError("--columns: a quote is not closed in '" + spec + "'");
  items.push_back(item);
  for (const std::string& entry : items) {
    if (entry.empty()) continue;
    const size_t eq = entry.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == entry.size())
      throw InputError("--columns: expected column=header or column=header:unit, got '" + entry + "'");
    const std::string column = entry.substr(0, eq), rest = entry.substr(eq + 1);
    ColumnSource source;
    std::string unit;
    bool has_unit = false;
    if (rest.front() == '"') {
      const size_t close = rest.find('"', 1);
      source.header = rest.substr(1, close - 1);
      const std::string after = rest.substr(close + 1);
      if (!after.empty() && after.front() != ':')
        throw InputError("--columns " + entry + ": expected :unit after the quoted header, got '" + after + "'");
      if (!after.empty()) unit = after.substr(1), has_unit = true;
    } else {
      // The source runs to the last ':' whose remainder is a unit: "Time (ms):ms", "Zeit: Messung".
      const size_t colon = rest.rfind(':');
      source.header = rest;
      if (colon != std::string::npos) {
        const std::string tail = rest.substr(colon + 1);
        const bool word = !tail.empty() && tail.find(' ') == std::string::npos;
        if (word) source.header = rest.substr(0, colon), unit = tail, has_unit = true;
      }
    }
    if (source.header.empty())
      throw InputError("--columns: expected column=header or column=header:unit, got '" + entry + "'");
    if (has_unit) {
      if (!ParseUnit(unit))
        throw InputError("--columns " + entry + ": unknown unit '" + unit + "' (known: " + KnownUnits() +
                         "; a header that holds ':' is quoted: " + column + "=\"" + rest + "\")");
      source.unit = unit;
    }
    if (!out.emplace(column, source).second) throw InputError("--columns: '" + column + "' is given twice");
  }
  return out;
}

namespace {

// The rig's input column `ic` of `table` as a spline, after checking its unit and that every
// sample of `channels` (rows of `table`) lies within its span.
std::shared_ptr<Waveform> ReadInputOf(const CsvTable& table, size_t tc, size_t ic, const RigDescription& rig,
                                      const std::vector<MeasuredChannel>& channels) {
  RequireUnit(table, ic, rig.input_unit, "the input " + rig.input);
  std::shared_ptr<Waveform> w = InputSamples(table, tc, ic, true, InfoOf(rig, rig.input));
  const double t0 = w->t.front(), t1 = w->t.back();
  for (const MeasuredChannel& ch : channels)
    for (size_t r : ch.rows)
      if (table.columns[tc][r] < t0 || table.columns[tc][r] > t1) {
        std::ostringstream os;
        os << table.Where(r) << ": '" << ch.name << "' sampled at t = " << table.columns[tc][r]
           << " s, outside the span of the measured input " << rig.input << " [" << t0 << ", "
           << t1 << "] s";
        throw InputError(os.str());
      }
  return w;
}

// One file of a --trace: its path and the LabVIEW segment named ("run.lvm#2"; 0: none).
struct TracePart {
  std::string file;
  size_t segment = 0;
};

TracePart ParsePart(const std::string& text) {
  if (std::filesystem::exists(text)) return {text, 0};
  const size_t hash = text.rfind('#');
  if (hash != std::string::npos && hash + 1 < text.size() &&
      std::all_of(text.begin() + static_cast<std::ptrdiff_t>(hash) + 1, text.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
      text.size() - hash <= 7)
    return {text.substr(0, hash), static_cast<size_t>(std::stoul(text.substr(hash + 1)))};
  return {text, 0};
}

std::vector<TracePart> SplitTrace(const std::string& trace) {
  if (std::filesystem::exists(trace)) return {{trace, 0}};
  std::vector<TracePart> parts;
  std::stringstream ss(trace);
  std::string part;
  while (std::getline(ss, part, '+'))
    if (!part.empty()) parts.push_back(ParsePart(part));
  if (parts.empty()) parts.push_back({trace, 0});
  return parts;
}

// The columns a .mat file is asked for, in order: t's source first, then the rig's columns.
std::vector<std::string> WantedColumns(const RigDescription& rig, const TraceFormat& format) {
  std::vector<std::string> wanted;
  if (const auto t = format.columns.find("t"); t != format.columns.end()) wanted.push_back(t->second.header);
  wanted.push_back("t");
  for (const auto& [column, source] : format.columns) wanted.push_back(source.header);
  wanted.push_back(rig.input);
  for (const OutputInfo& o : rig.outputs) wanted.push_back(o.name);
  return wanted;
}

CsvTable ReadPart(const TracePart& part, const RigDescription& rig, const TraceFormat& format) {
  if (!std::filesystem::exists(part.file)) throw InputError(part.file + ": no such file");
  if (IsMatFile(part.file)) {
    if (part.segment) throw InputError(part.file + "#" + std::to_string(part.segment) + ": a .mat file has no segments");
    return ReadMatTable(part.file, WantedColumns(rig, format));
  }
  CsvDialect dialect = format.dialect;
  dialect.defer_unit_errors = true;
  if (IsLvmFile(part.file)) {
    size_t segment = part.segment;
    if (segment == 0) {
      const size_t n = LvmSegmentCount(part.file);
      if (n != 1)
        throw InputError(part.file + ": a LabVIEW file of " + std::to_string(n) + " segments: name one (" + part.file +
                         "#2 for the second), or give the file alone for one trace per segment");
      segment = 1;
    }
    return ReadLvmSegment(part.file, segment, dialect);
  }
  if (part.segment) throw InputError(part.file + "#" + std::to_string(part.segment) + ": only a LabVIEW .lvm file has segments");
  return ReadCsv(part.file, dialect);
}

// "Time" for a header that names a time ("Time", "Zeit [ms]", "timestamp", "t_us"), else "".
std::string TimeLikeHeader(const CsvTable& table) {
  for (size_t c = 0; c < table.names.size(); ++c) {
    std::string n = table.names[c];
    for (char& ch : n) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (n.find("time") != std::string::npos || n.find("zeit") != std::string::npos || n.find("temps") != std::string::npos ||
        n.find("tiempo") != std::string::npos || n.rfind("t_", 0) == 0 || n == "x_value" || n == "sec" || n == "seconds")
      return table.headers[c];
  }
  return "";
}

// The time column of `table` (after --columns), or one made from --sample-time.
size_t TimeColumn(CsvTable& table, const RigDescription& rig, const TraceFormat& format) {
  const auto tc = table.Find("t");
  if (tc && !table.names[*tc].empty()) {
    if (format.sample_time)
      throw InputError(table.file + ": --sample-time is for a file without a time column; this one has '" +
                       table.headers[*tc] + "' (give one or the other)");
    return *tc;
  }
  if (format.sample_time) {
    std::vector<double> t(table.rows());
    for (size_t r = 0; r < t.size(); ++r) t[r] = static_cast<double>(r) * *format.sample_time;
    table.AddColumn("t", std::move(t), std::vector<uint8_t>(table.rows(), 1));
    table.headers.back() = "t (--sample-time)";
    table.units.back() = "s";
    table.notes.push_back(table.file + ": t = k * " + Exact(*format.sample_time) + " s from the first row (--sample-time)");
    return table.names.size() - 1;
  }
  std::string why = table.file + ": missing column 't' (the columns found: " + table.ColumnList() + ")";
  if (table.headerless) {
    std::string example = "t=1";
    size_t k = 2;
    if (!rig.input.empty() && rig.input_required) example += "," + rig.input + "=" + std::to_string(k++);
    for (const OutputInfo& o : rig.outputs)
      if (o.measurable && k <= table.names.size()) example += "," + o.name + "=" + std::to_string(k++);
    why += ": the file has no header row: map its columns by position, e.g. --columns " + example +
           " (add :<unit> where not SI), or give --sample-time <s> if it has no time column";
  } else if (const std::string guess = TimeLikeHeader(table); !guess.empty()) {
    why += ": give --columns t=" + AsSource(guess) + " (add :ms, :us, ... if it is not in s), or --sample-time <s> "
           "for a file without a time column";
  } else {
    why += ": name the time column with --columns t=<header> (or t=<position>), or give --sample-time <s> for "
           "a file without one";
  }
  throw InputError(why);
}

// One file of a trace, read and checked on its own clock.
struct FileTrace {
  CsvTable table;
  size_t tc = 0;
  std::optional<size_t> ic;
  std::vector<MeasuredChannel> channels;  // rows of `table`
};

FileTrace ReadFileTrace(CsvTable table, const RigDescription& rig, const TraceFormat& format,
                        std::vector<std::string>* notes) {
  FileTrace f;
  f.tc = TimeColumn(table, rig, format);
  const size_t tc = f.tc;
  RequireUnit(table, tc, "s", "the time t");
  table.RequireStrictlyIncreasing(tc);
  std::string predicted;
  for (const OutputInfo& o : rig.outputs)
    if (o.measurable) predicted += (predicted.empty() ? "" : ", ") + o.name;
  for (size_t c = 0; c < table.names.size(); ++c) {
    const std::string& name = table.names[c];
    if (c == tc || (table.Find(rig.input) == c && !name.empty())) continue;
    const auto own = std::find_if(rig.outputs.begin(), rig.outputs.end(), [&](const OutputInfo& o) {
      return table.Find(o.name) == c && !name.empty();
    });
    if (own != rig.outputs.end() && own->measurable) continue;
    if (own == rig.outputs.end() && !name.empty())
      if (const RigDescription* other = OtherRigWithColumn(rig, name))
        throw InputError(table.file + ": column '" + table.headers[c] + "' is a " + other->system +
                         " channel; the " + rig.system + " model has no such channel (it predicts " +
                         predicted + ", driven by " + rig.input + "; the columns found: " +
                         table.ColumnList() + "; map another column to it with --columns)");
    notes->push_back(table.file + ": column '" + table.headers[c] + "' is not a measured channel of the " +
                     rig.system + " model; ignored" + (name.empty() ? " (map it by position with --columns)" : ""));
  }
  f.channels = ReadChannels(table, rig);
  if (const auto ic = table.Find(rig.input); ic && !table.names[*ic].empty()) f.ic = ic;
  notes->insert(notes->end(), table.notes.begin(), table.notes.end());
  f.table = std::move(table);
  return f;
}

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

std::string FirstChannel(const RigDescription& rig) {
  for (const OutputInfo& o : rig.outputs)
    if (o.measurable) return o.name;
  return rig.input;
}

}  // namespace

std::vector<std::string> TraceFiles(const std::string& trace) {
  std::vector<std::string> files;
  for (const TracePart& p : SplitTrace(trace)) files.push_back(p.file);
  return files;
}

std::vector<std::string> ExpandTrace(const std::string& trace) {
  const std::vector<TracePart> parts = SplitTrace(trace);
  if (parts.size() != 1 || parts[0].segment != 0 || !std::filesystem::exists(parts[0].file) ||
      IsMatFile(parts[0].file) || !IsLvmFile(parts[0].file))
    return {trace};
  const size_t n = LvmSegmentCount(parts[0].file);
  if (n <= 1) return {trace};
  std::vector<std::string> out;
  for (size_t k = 1; k <= n; ++k) out.push_back(trace + "#" + std::to_string(k));
  return out;
}

std::string TraceStem(const std::string& trace) {
  const TracePart first = SplitTrace(trace).front();
  return Stem(first.file) + (first.segment ? "_" + std::to_string(first.segment) : "");
}

TraceData ReadTrace(const std::string& path, const RigDescription& rig, const TraceFormat& format) {
  const std::vector<TracePart> parts = SplitTrace(path);
  const bool merged = parts.size() > 1;
  TraceData out;
  out.file = path;
  std::vector<FileTrace> files;
  std::set<std::string> used;
  for (const TracePart& part : parts) {
    CsvTable table = ReadPart(part, rig, format);
    ApplyColumnSources(table, rig, format.columns, merged, &used);
    files.push_back(ReadFileTrace(std::move(table), rig, format, &out.notes));
  }
  for (const auto& [column, source] : format.columns)
    if (!used.count(column)) {
      std::string found;
      for (const FileTrace& f : files) found += (found.empty() ? "" : "; ") + f.table.file + ": " + f.table.ColumnList();
      throw InputError(path + ": --columns " + column + "=" + source.header + ": no file has a column '" +
                       source.header + "' (the columns found: " + found + ")");
    }
  std::string predicted;
  for (const OutputInfo& o : rig.outputs)
    if (o.measurable) predicted += (predicted.empty() ? "" : ", ") + o.name;
  // The reference clock: the file with the input, else the first.
  size_t ref = 0;
  bool has_input = false;
  for (size_t k = 0; k < files.size(); ++k) {
    if (!files[k].ic) continue;
    if (has_input)
      throw InputError(path + ": the input " + rig.input + " is in " + files[ref].table.file + " and in " +
                       files[k].table.file + "; give it in one file");
    ref = k, has_input = true;
  }
  for (size_t k = 0; k < files.size(); ++k)
    CheckTimeBase(files[k].table, files[k].tc, rig, files[k].ic.has_value(), format, &out.notes);
  size_t channels = 0;
  for (const FileTrace& f : files) channels += f.channels.size();
  if (channels == 0)
    throw InputError(path + ": no measured channel (" + predicted + ") to fit (the columns found: " +
                     [&] { std::string s; for (const FileTrace& f : files) s += (s.empty() ? "" : "; ") + f.table.ColumnList(); return s; }() +
                     "; map a column to one with --columns " + FirstChannel(rig) + "=<header or position>)");
  if (!has_input && rig.input_required)
    throw InputError(path + ": no column '" + rig.input + "': the " + rig.system + " identification is driven by its " +
                     "measured input " + rig.input + " (map it with --columns " + rig.input + "=<header or position>; "
                     "measured in another file of the same experiment, on its own clock: --trace daq.csv+this.csv)");
  if (!merged) {
    FileTrace& f = files[0];
    out.t = f.table.columns[f.tc];
    out.channels = std::move(f.channels);
    if (f.ic) out.input = ReadInputOf(f.table, f.tc, *f.ic, rig, out.channels);
  } else {
    // One experiment from several files: t is the union of their times, each file's rows
    // placed on it (date-time clocks aligned; the others each from its own zero).
    const CsvTable& rt = files[ref].table;
    const double t0 = rt.columns[files[ref].tc].front(), t1 = rt.columns[files[ref].tc].back();
    std::vector<std::vector<double>> times(files.size());
    std::set<std::string> stems;
    for (size_t k = 0; k < files.size(); ++k) {
      const CsvTable& t = files[k].table;
      double shift = 0.0;
      const auto& e = t.epoch_ns[files[k].tc];
      const auto& er = rt.epoch_ns[files[ref].tc];
      if (e && er) shift = static_cast<double>(*e - *er) * 1e-9;
      times[k] = t.columns[files[k].tc];
      for (double& x : times[k]) x += shift;
      if (!stems.insert(Stem(t.file)).second)
        throw InputError(path + ": two files named '" + Stem(t.file) + "': each file's clock is named by its stem (" +
                         Stem(t.file) + ".clock); rename one");
      if (k != ref && !(e && er))
        out.notes.push_back(path + ": " + t.file + " and " + rt.file + " count t each from its own zero; their clock "
                            "offset is " + Stem(t.file) + ".clock (--sensors or --free)");
    }
    // Another file's sample is kept where its time less the clock offset (given or the fit's
    // start) lies within the input file's span, and not before the span's start (the model
    // starts there).
    std::vector<double> offset(files.size(), 0.0);
    for (size_t k = 0; k < files.size(); ++k)
      if (const auto c = format.clocks.find(Stem(files[k].table.file)); c != format.clocks.end() && k != ref)
        offset[k] = c->second;
    auto kept = [&](size_t k, double x) { return k == ref || (x >= t0 && x - offset[k] >= t0 && x - offset[k] <= t1); };
    std::vector<double> all;
    for (size_t k = 0; k < files.size(); ++k)
      for (double x : times[k])
        if (kept(k, x)) all.push_back(x);
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    out.t = all;
    std::set<std::string> given;
    for (size_t k = 0; k < files.size(); ++k) {
      size_t dropped = 0;
      std::vector<std::string> names;
      for (MeasuredChannel& ch : files[k].channels) {
        if (!given.insert(ch.name).second)
          throw InputError(path + ": channel " + ch.name + " is in two of the files (" + files[k].table.file +
                           " and another); give each channel in one file");
        MeasuredChannel placed = ch;
        placed.rows.clear();
        placed.values.clear();
        for (size_t j = 0; j < ch.rows.size(); ++j) {
          const double x = times[k][ch.rows[j]];
          if (!kept(k, x)) {
            ++dropped;
            continue;
          }
          placed.rows.push_back(static_cast<size_t>(std::lower_bound(all.begin(), all.end(), x) - all.begin()));
          placed.values.push_back(ch.values[j]);
        }
        if (placed.rows.size() < kMinChannelSamples)
          throw InputError(files[k].table.file + ": column '" + ch.name + "' has " + std::to_string(placed.rows.size()) +
                           " samples within the span of " + rt.file + " [" + Exact(t0) + ", " + Exact(t1) +
                           "] s on its clock (offset " + Exact(offset[k]) + " s), too few to fit (need at least " +
                           std::to_string(kMinChannelSamples) + "); give the clock offset, --sensors " +
                           Stem(files[k].table.file) + ".clock=<s> (" + files[k].table.file + "'s t minus " + rt.file + "'s)");
        names.push_back(ch.name);
        out.channels.push_back(std::move(placed));
      }
      if (dropped)
        out.notes.push_back(files[k].table.file + ": " + std::to_string(dropped) + " samples outside the span of " +
                            rt.file + " (on its clock, offset " + Exact(offset[k]) + " s) are not fitted");
      if (k != ref && !names.empty()) out.clocks[Stem(files[k].table.file)] = names;
    }
    std::sort(out.channels.begin(), out.channels.end(),
              [](const MeasuredChannel& a, const MeasuredChannel& b) { return a.output < b.output; });
    if (files[ref].ic) out.input = ReadInputOf(rt, files[ref].tc, *files[ref].ic, rig, files[ref].channels);
  }
  if (format.switch_on) {
    std::string from = "given";
    const double t_on = std::isnan(*format.switch_on) ? SwitchOnTime(out, &from) : *format.switch_on;
    StartAtSwitchOn(out, t_on);
    std::ostringstream os;
    os << path << ": switch-on at t = " << t_on << " s (" << (from == "given" ? "given" : "detected from " + from)
       << "): t is counted from it, earlier rows are not fitted";
    out.notes.push_back(os.str());
  }
  return out;
}

double SwitchOnTime(const TraceData& trace, std::string* from) {
  std::vector<double> t, y;
  if (trace.input) {
    t = trace.input->t, y = trace.input->v;
    *from = "the input";
  } else {
    const MeasuredChannel& ch = trace.channels.front();
    for (size_t r : ch.rows) t.push_back(trace.t[r]);
    y = ch.values;
    *from = ch.name;
  }
  double largest = 0.0;
  for (double v : y) largest = std::max(largest, std::fabs(v));
  const double threshold = std::max(5.0 * EstimateNoise(y), 0.02 * largest);
  size_t k = 0;
  while (k < y.size() && std::fabs(y[k]) <= threshold) ++k;
  return k == 0 || k == y.size() ? trace.t.front() : t[k - 1];
}

void StartAtSwitchOn(TraceData& trace, double t_on) {
  if (!(t_on >= trace.t.front() && t_on < trace.t.back())) {
    std::ostringstream os;
    os << trace.file << ": the switch-on time " << t_on << " s lies outside the trace's t = ["
       << trace.t.front() << ", " << trace.t.back() << "] s";
    throw InputError(os.str());
  }
  const size_t first = static_cast<size_t>(std::lower_bound(trace.t.begin(), trace.t.end(), t_on) - trace.t.begin());
  const size_t added = trace.t[first] > t_on ? 1 : 0;  // a row at the switch-on itself
  std::vector<double> t(added, 0.0);
  for (size_t r = first; r < trace.t.size(); ++r) t.push_back(trace.t[r] - t_on);
  trace.t = std::move(t);
  for (MeasuredChannel& ch : trace.channels) {
    std::vector<size_t> rows;
    std::vector<double> values;
    for (size_t k = 0; k < ch.rows.size(); ++k)
      if (ch.rows[k] >= first) rows.push_back(ch.rows[k] - first + added), values.push_back(ch.values[k]);
    if (rows.size() < kMinChannelSamples)
      throw InputError(trace.file + ": after the switch-on, '" + ch.name + "' has " + std::to_string(rows.size()) +
                       " samples, fewer than " + std::to_string(kMinChannelSamples));
    ch.rows = std::move(rows);
    ch.values = std::move(values);
  }
  if (!trace.input) return;
  const std::vector<double>& ti = trace.input->t;
  size_t from = static_cast<size_t>(std::upper_bound(ti.begin(), ti.end(), t_on) - ti.begin());
  if (from > 0) --from;  // the last input sample at or before the switch-on
  auto w = std::make_shared<Waveform>();
  w->source = trace.input->source;
  for (size_t k = from; k < ti.size(); ++k) w->t.push_back(ti[k] - t_on), w->v.push_back(trace.input->v[k]);
  w->FitCubicSpline();
  trace.input = w;
}

}  // namespace maglev
