#include "io/trace_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "common/errors.h"
#include "io/csv.h"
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

// Renames and rescales the columns that --columns maps to the rig's columns.
void ApplyColumnSources(CsvTable& table, const RigDescription& rig,
                        const std::map<std::string, ColumnSource>& sources) {
  for (const auto& [column, source] : sources) {
    if (column != "t" && !IsColumnOf(rig, column)) {
      std::string known = "t, " + rig.input;
      for (const OutputInfo& o : rig.outputs) known += ", " + o.name;
      throw InputError("--columns: '" + column + "' is not a column of the " + rig.system +
                       " rig (" + known + ")");
    }
    const auto c = table.Find(source.header);
    if (!c)
      throw InputError(table.file + ": --columns " + column + "=" + source.header + ": no column '" +
                       source.header + "' (the columns found: " + table.ColumnList() + ")");
    if (const auto other = table.Find(column); other && *other != *c)
      throw InputError(table.file + ": --columns maps '" + table.headers[*c] + "' to " + column +
                       ", but the file has a column '" + table.headers[*other] + "' too");
    table.names[*c] = column;
    if (source.unit.empty()) continue;
    if (!table.units[*c].empty())
      throw InputError(table.file + ": column '" + table.headers[*c] + "' has its unit in the header; "
                       "--columns " + column + "=" + source.header + ":" + source.unit + " gives another");
    const std::optional<UnitScale> scale = ParseUnit(source.unit);  // checked by ParseColumnSources
    table.Rescale(*c, scale->factor, scale->si);
  }
}

// InputError if column `c` carries a unit other than `si` (its values are then not `what`).
void RequireUnit(const CsvTable& table, size_t c, const std::string& si, const std::string& what) {
  if (table.units[c].empty() || table.units[c] == si) return;
  throw InputError(table.file + ": column '" + table.headers[c] + "' is in " + table.units[c] +
                   ", but " + what + " is in " + si);
}

// Gaps in the time base, an interval above 10× the median: InputError naming the lines if the
// trace has the input and `bridge` is false, else a note.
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
    if (table.units[tc].empty() && span / 1000.0 <= rig.max_span)
      os << "; if t is in ms, label its header 't [ms]' or give --columns t=<header>:ms";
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

// InputError naming the line of the first value of column `c` beyond kMaxPlausibleMagnitude.
void RequirePlausible(const CsvTable& table, size_t c) {
  for (size_t r = 0; r < table.rows(); ++r) {
    if (!table.present[c][r] || std::fabs(table.columns[c][r]) <= kMaxPlausibleMagnitude) continue;
    std::ostringstream os;
    os << table.file << ":" << table.lines[r] << ": column '" << table.names[c] << "': value "
       << table.columns[c][r] << " is implausible for a measured channel (|value| <= "
       << kMaxPlausibleMagnitude << " in SI units)";
    throw InputError(os.str());
  }
}

std::vector<MeasuredChannel> ReadChannels(const CsvTable& table, const RigDescription& rig) {
  std::vector<MeasuredChannel> channels;
  for (size_t c = 0; c < rig.outputs.size(); ++c) {
    const OutputInfo& info = rig.outputs[c];
    const auto column = table.Find(info.name);
    if (!info.measurable || !column) continue;
    RequireUnit(table, *column, info.unit, "channel " + info.name);
    RequirePlausible(table, *column);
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
std::shared_ptr<Waveform> InputSamples(const CsvTable& table, size_t tc, size_t c, bool spline) {
  RequirePlausible(table, c);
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
      throw InputError(table.file + ":" + std::to_string(lines[k]) + ": column '" + table.names[c] +
                       "': values too large to interpolate between this row and the next");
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
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('='), colon = item.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size() || colon == eq + 1)
      throw InputError("--columns: expected column=header or column=header:unit, got '" + item + "'");
    ColumnSource source;
    source.header = item.substr(eq + 1, colon == std::string::npos ? std::string::npos : colon - eq - 1);
    if (colon != std::string::npos) {
      source.unit = item.substr(colon + 1);
      if (!ParseUnit(source.unit))
        throw InputError("--columns " + item + ": unknown unit '" + source.unit + "' (known: " +
                         KnownUnits() + ")");
    }
    if (!out.emplace(item.substr(0, eq), source).second)
      throw InputError("--columns: '" + item.substr(0, eq) + "' is given twice");
  }
  return out;
}

namespace {

// The rig's input column `ic` of `table` as a spline, after checking its unit and that every
// sample of `trace`'s channels lies within its span.
std::shared_ptr<Waveform> ReadInputOf(const CsvTable& table, size_t tc, size_t ic, const RigDescription& rig,
                                      const TraceData& trace) {
  const std::string& path = trace.file;
  RequireUnit(table, ic, rig.input_unit, "the input " + rig.input);
  std::shared_ptr<Waveform> w = InputSamples(table, tc, ic, true);
  const double t0 = w->t.front(), t1 = w->t.back();
  for (const MeasuredChannel& ch : trace.channels)
    for (size_t r : ch.rows)
      if (trace.t[r] < t0 || trace.t[r] > t1) {
        std::ostringstream os;
        os << path << ":" << table.lines[r] << ": '" << ch.name << "' sampled at t = " << trace.t[r]
           << " s, outside the span of the measured input " << rig.input << " [" << t0 << ", "
           << t1 << "] s";
        throw InputError(os.str());
      }
  return w;
}

}  // namespace

TraceData ReadTrace(const std::string& path, const RigDescription& rig, const TraceFormat& format) {
  CsvTable table = ReadCsv(path, format.dialect);
  ApplyColumnSources(table, rig, format.columns);
  TraceData out;
  out.file = path;
  const size_t tc = table.Require("t");
  RequireUnit(table, tc, "s", "the time t");
  table.RequireStrictlyIncreasing(tc);
  out.t = table.columns[tc];
  std::string predicted;
  for (const OutputInfo& o : rig.outputs)
    if (o.measurable) predicted += (predicted.empty() ? "" : ", ") + o.name;
  for (size_t c = 0; c < table.names.size(); ++c) {
    const std::string& name = table.names[c];
    if (c == tc || table.Find(rig.input) == c) continue;
    const auto own = std::find_if(rig.outputs.begin(), rig.outputs.end(), [&](const OutputInfo& o) {
      return table.Find(o.name) == c;
    });
    if (own != rig.outputs.end() && own->measurable) continue;
    if (own == rig.outputs.end())
      if (const RigDescription* other = OtherRigWithColumn(rig, name))
        throw InputError(path + ": column '" + table.headers[c] + "' is a " + other->system +
                         " channel; the " + rig.system + " model has no such channel (it predicts " +
                         predicted + ", driven by " + rig.input + "; the columns found: " +
                         table.ColumnList() + ")");
    out.notes.push_back(path + ": column '" + table.headers[c] + "' is not a measured channel of the " +
                        rig.system + " model; ignored");
  }
  out.channels = ReadChannels(table, rig);
  if (out.channels.empty())
    throw InputError(path + ": no measured channel (" + predicted + ") to fit (the columns found: " +
                     table.ColumnList() + ")");
  const auto ic = table.Find(rig.input);
  CheckTimeBase(table, tc, rig, ic.has_value(), format, &out.notes);
  if (!ic && rig.input_required)
    throw InputError(path + ": no column '" + rig.input + "': the " + rig.system +
                     " identification is driven by its measured input " + rig.input);
  if (ic) out.input = ReadInputOf(table, tc, *ic, rig, out);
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
