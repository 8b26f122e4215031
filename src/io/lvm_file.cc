#include "io/lvm_file.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "io/units.h"

namespace maglev {
namespace {

const char kEnd[] = "***End_of_Header***";

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\r' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\r' || s[e - 1] == '\t')) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, sep)) cells.push_back(Trim(cell));
  if (!line.empty() && line.back() == sep) cells.emplace_back();
  return cells;
}

// The first cell of `line` ("" for an empty line).
std::string FirstCell(const std::string& line, char sep) {
  const std::vector<std::string> cells = Split(line, sep);
  return cells.empty() ? "" : cells.front();
}

struct Segment {
  std::vector<TextLine> header;  // its header block's lines (key, values)
  TextLine names;                // its names row (X_Value, ..., Comment)
  std::vector<TextLine> rows;
};

struct LvmFile {
  char separator = '\t';
  bool decimal_comma = false;
  std::string x_columns = "One";
  std::vector<Segment> segments;
};

std::vector<TextLine> Lines(const std::string& path, TextEncoding encoding, std::string* note) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  std::istringstream text(DecodeText(bytes.str(), encoding, path, note));
  std::vector<TextLine> lines;
  std::string line;
  for (int n = 1; std::getline(text, line); ++n) lines.push_back({n, line});
  return lines;
}

bool StartsNumber(const std::string& cell) {
  return !cell.empty() && (std::isdigit(static_cast<unsigned char>(cell[0])) || cell[0] == '-' || cell[0] == '+' ||
                           cell[0] == '.' || cell[0] == ',');
}

LvmFile Parse(const std::string& path, const std::vector<TextLine>& lines) {
  LvmFile f;
  size_t k = 0;
  if (lines.empty() || Trim(lines[0].text).rfind("LabVIEW Measurement", 0) != 0)
    throw InputError(path + ":1: not a LabVIEW measurement file (its first line is not 'LabVIEW Measurement')");
  for (++k; k < lines.size(); ++k) {  // the file header
    const std::vector<std::string> cells = Split(lines[k].text, '\t');
    const std::string key = cells.empty() ? "" : cells[0];
    if (key == kEnd) break;
    const std::string value = cells.size() > 1 ? cells[1] : "";
    if (key == "Separator") {
      if (value != "Tab" && value != "Comma")
        throw InputError(path + ":" + std::to_string(lines[k].number) + ": Separator '" + value + "': expected Tab or Comma");
      f.separator = value == "Tab" ? '\t' : ',';
    } else if (key == "Decimal_Separator") {
      f.decimal_comma = value == ",";
    } else if (key == "X_Columns") {
      if (value != "One" && value != "No" && value != "Multi")
        throw InputError(path + ":" + std::to_string(lines[k].number) + ": X_Columns '" + value + "': expected One, No or Multi");
      f.x_columns = value;
    }
  }
  if (k >= lines.size()) throw InputError(path + ": the file header block has no " + kEnd + " line");
  ++k;
  while (k < lines.size()) {
    while (k < lines.size() && Trim(lines[k].text).empty()) ++k;
    if (k >= lines.size()) break;
    Segment s;
    for (; k < lines.size() && FirstCell(lines[k].text, f.separator) != kEnd && FirstCell(lines[k].text, '\t') != kEnd; ++k)
      s.header.push_back(lines[k]);
    if (k >= lines.size())
      throw InputError(path + ":" + std::to_string(s.header.empty() ? lines.back().number : s.header.front().number) +
                       ": a segment's header block has no " + kEnd + " line");
    ++k;
    while (k < lines.size() && Trim(lines[k].text).empty()) ++k;
    if (k >= lines.size())
      throw InputError(path + ": segment " + std::to_string(f.segments.size() + 1) + " has no names row and no data");
    s.names = lines[k++];
    for (; k < lines.size(); ++k) {
      const std::string first = FirstCell(lines[k].text, f.separator);
      if (!first.empty() && !StartsNumber(first)) break;  // the next segment's header block
      if (!Trim(lines[k].text).empty()) s.rows.push_back(lines[k]);
    }
    f.segments.push_back(std::move(s));
  }
  if (f.segments.empty()) throw InputError(path + ": no segment after the file header");
  return f;
}

// The values of header key `key` of a segment (after the key), or empty.
std::vector<std::string> HeaderValues(const Segment& s, const std::string& key, char sep) {
  for (const TextLine& l : s.header) {
    std::vector<std::string> cells = Split(l.text, sep);
    if (!cells.empty() && cells[0] == key) return std::vector<std::string>(cells.begin() + 1, cells.end());
  }
  return {};
}

}  // namespace

bool IsLvmFile(const std::string& path) {
  const size_t dot = path.rfind('.');
  if (dot != std::string::npos) {
    std::string ext = path.substr(dot);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".lvm") return true;
  }
  std::ifstream in(path, std::ios::binary);
  std::string first;
  std::getline(in, first);
  return first.rfind("LabVIEW Measurement", 0) == 0;
}

size_t LvmSegmentCount(const std::string& path) {
  std::string note;
  return Parse(path, Lines(path, TextEncoding::kAuto, &note)).segments.size();
}

CsvTable ReadLvmSegment(const std::string& path, size_t segment, const CsvDialect& dialect) {
  std::string note;
  const LvmFile f = Parse(path, Lines(path, dialect.encoding, &note));
  if (segment < 1 || segment > f.segments.size())
    throw InputError(path + ": no segment " + std::to_string(segment) + " (the file has " +
                     std::to_string(f.segments.size()) + ")");
  const Segment& s = f.segments[segment - 1];
  const char sep = f.separator;
  // The names row without its Comment column; a Multi file's later X columns numbered.
  std::vector<std::string> names = Split(s.names.text, sep);
  while (!names.empty() && (names.back().empty() || names.back() == "Comment")) names.pop_back();
  size_t x_seen = 0;
  for (std::string& n : names)
    if (n == "X_Value" && x_seen++ > 0) n = "X_Value " + std::to_string(x_seen);
  const size_t width = names.size();
  auto join = [sep](const std::vector<std::string>& cells) {
    std::string out;
    for (size_t c = 0; c < cells.size(); ++c) out += (c ? std::string(1, sep) : "") + cells[c];
    return out;
  };
  std::vector<TextLine> table_lines = {{s.names.number, join(names)}};
  // Y_Unit_Label: one unit per channel (not the X columns); those ParseUnit knows become a units row.
  const std::vector<std::string> labels = HeaderValues(s, "Y_Unit_Label", sep);
  if (!labels.empty()) {
    std::vector<std::string> units(width);
    size_t channel = 0;
    bool any = false;
    for (size_t c = 0; c < width; ++c) {
      if (names[c].rfind("X_Value", 0) == 0) {
        units[c] = "s";
        continue;
      }
      if (channel < labels.size() && ParseUnit(labels[channel])) units[c] = labels[channel], any = true;
      ++channel;
    }
    if (any) table_lines.push_back({s.header.front().number, join(units)});
  }
  for (const TextLine& row : s.rows) {
    std::vector<std::string> cells = Split(row.text, sep);
    if (cells.size() > width) cells.resize(width);  // the Comment cell
    table_lines.push_back({row.number, join(cells)});
  }
  CsvDialect d = dialect;
  d.delimiter = sep;
  d.decimal_comma = f.decimal_comma;
  d.no_header = false;
  d.defer_unit_errors = true;
  CsvTable table = ParseCsvLines(path, table_lines, d);
  if (!note.empty()) table.notes.insert(table.notes.begin(), note);
  if (f.x_columns == "No") {
    // t = X0 + k Delta_X of the first channel.
    const std::vector<std::string> x0 = HeaderValues(s, "X0", sep), dx = HeaderValues(s, "Delta_X", sep);
    const std::optional<double> t0 = x0.empty() ? std::nullopt : ParseCellNumber(x0[0], d, nullptr);
    const std::optional<double> step = dx.empty() ? std::nullopt : ParseCellNumber(dx[0], d, nullptr);
    if (!t0 || !step || !(*step > 0.0))
      throw InputError(path + ": segment " + std::to_string(segment) +
                       " has no X column (X_Columns No) and no X0 and Delta_X > 0 in its header");
    std::vector<double> t(table.rows());
    for (size_t r = 0; r < t.size(); ++r) t[r] = *t0 + static_cast<double>(r) * *step;
    table.AddColumn("t", std::move(t), std::vector<uint8_t>(table.rows(), 1));
    table.headers.back() = "X_Value";
    table.units.back() = "s";
  } else if (const auto x = table.Find("X_Value")) {
    table.names[*x] = "t";
  }
  table.notes.push_back(path + ": LabVIEW segment " + std::to_string(segment) + " of " + std::to_string(f.segments.size()));
  return table;
}

}  // namespace maglev
