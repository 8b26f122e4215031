#include "io/csv.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "io/csv_writer.h"
#include "io/units.h"

namespace maglev {
namespace {

// `s` without leading and trailing blanks: spaces, carriage returns and (unless they separate
// the cells) tabs.
std::string Trim(std::string_view s, bool tabs = true) {
  auto blank = [tabs](char c) { return c == ' ' || c == '\r' || (tabs && c == '\t'); };
  size_t b = 0, e = s.size();
  while (b < e && blank(s[b])) ++b;
  while (e > b && blank(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The cells of a line split at `delimiter` outside double quotes; a quoted cell loses its
// quotes ("" inside is a quote). Cells are trimmed of blanks (not of tabs when tab separates).
std::vector<std::string> SplitCells(const std::string& line, char delimiter) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (ch == '"') {
      if (quoted && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else {
        quoted = !quoted;
      }
    } else if (ch == delimiter && !quoted) {
      cells.push_back(Trim(cell, delimiter != '\t'));
      cell.clear();
    } else {
      cell += ch;
    }
  }
  cells.push_back(Trim(cell, delimiter != '\t'));
  return cells;
}

// The most frequent of , ; and tab outside quotes (',' if none, or the other two with a
// decimal comma).
char DetectDelimiter(const std::string& header, bool decimal_comma) {
  size_t count[3] = {0, 0, 0};
  const char candidates[3] = {',', ';', '\t'};
  bool quoted = false;
  for (char ch : header) {
    if (ch == '"') quoted = !quoted;
    for (int k = 0; k < 3 && !quoted; ++k) count[k] += ch == candidates[k];
  }
  int best = decimal_comma ? 1 : 0;
  for (int k = decimal_comma ? 1 : 0; k < 3; ++k)
    if (count[k] > count[best]) best = k;
  return candidates[best];
}

std::string DelimiterName(char d) { return d == '\t' ? "tab" : std::string("'") + d + "'"; }

bool IsMissing(const std::string& cell) {
  if (cell.empty() || cell == "-" || cell == "NA") return true;
  return Lower(cell) == "nan";
}

// "t [ms]" → ("t", "ms"); "i1 (mA)" → ("i1", "mA"); "z" → ("z", "").
std::pair<std::string, std::string> SplitUnit(const std::string& header) {
  if (header.size() >= 2) {
    const char close = header.back();
    const char open = close == ']' ? '[' : close == ')' ? '(' : '\0';
    const size_t at = open ? header.rfind(open) : std::string::npos;
    if (at != std::string::npos && at > 0)
      return {Trim(header.substr(0, at)), Trim(header.substr(at + 1, header.size() - at - 2))};
  }
  return {header, ""};
}

}  // namespace

std::optional<size_t> CsvTable::Find(std::string_view name) const {
  const std::string wanted = Lower(name);
  for (size_t c = 0; c < names.size(); ++c)
    if (Lower(names[c]) == wanted) return c;
  return std::nullopt;
}

std::string CsvTable::ColumnList() const {
  std::string s;
  for (const std::string& h : headers) s += (s.empty() ? "" : ", ") + h;
  return s;
}

size_t CsvTable::Require(std::string_view name) const {
  auto c = Find(name);
  if (!c)
    throw InputError(file + ": missing column '" + std::string(name) + "' (the columns found: " +
                     ColumnList() + ")");
  return *c;
}

std::vector<double> CsvTable::Values(size_t column) const {
  std::vector<double> out;
  for (size_t r = 0; r < rows(); ++r)
    if (present[column][r]) out.push_back(columns[column][r]);
  return out;
}

void CsvTable::RequireStrictlyIncreasing(size_t column) const {
  for (size_t r = 0; r < rows(); ++r) {
    if (!present[column][r])
      throw InputError(file + ":" + std::to_string(lines[r]) + ": column '" + headers[column] +
                       "' is empty; it must be given on every row");
    if (r == 0 || columns[column][r] > columns[column][r - 1]) continue;
    const bool repeated = columns[column][r] == columns[column][r - 1];
    std::ostringstream os;
    os.precision(10);
    os << file << ":" << lines[r] << ": column '" << headers[column]
       << "' must be strictly increasing: " << columns[column][r]
       << (repeated ? " repeats the value of line " : " follows ");
    if (!repeated) os << columns[column][r - 1] << " of line ";
    os << lines[r - 1];
    if (names[column] == "t") os << (repeated ? " (a duplicated timestamp)" : " (time runs backwards)");
    throw InputError(os.str());
  }
}

void CsvTable::Rescale(size_t c, double factor, const std::string& si_unit) {
  for (double& v : columns[c]) v *= factor;
  units[c] = si_unit;
}

CsvTable ReadCsv(const std::string& path, const CsvDialect& dialect) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  if (dialect.decimal_comma && dialect.delimiter == ',')
    throw InputError(path + ": a decimal comma needs another delimiter than ','");
  CsvTable table;
  table.file = path;
  std::string line;
  int line_no = 0;
  bool have_header = false;
  std::vector<double> factors;  // per column: SI value = factor × written value
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // UTF-8 BOM
    const std::string trimmed = Trim(line, !have_header || table.delimiter != '\t');
    if (trimmed.empty() || trimmed[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(line_no);
    if (!have_header) {
      table.delimiter = dialect.delimiter ? dialect.delimiter : DetectDelimiter(trimmed, dialect.decimal_comma);
      for (const std::string& cell : SplitCells(trimmed, table.delimiter)) {
        if (cell.empty())
          throw InputError(where + ": empty column name in header (the header read with delimiter " +
                           DelimiterName(table.delimiter) + ": '" + trimmed + "')");
        const auto [name, unit] = SplitUnit(cell);
        if (table.Find(name))
          throw InputError(where + ": duplicate column '" + name + "' (names are matched ignoring case)");
        double factor = 1.0;
        std::string si;
        if (!unit.empty()) {
          const std::optional<UnitScale> scale = ParseUnit(unit);
          if (!scale)
            throw InputError(where + ": column '" + cell + "': unknown unit '" + unit + "' (known: " +
                             KnownUnits() + ")");
          factor = scale->factor;
          si = scale->si;
        }
        table.names.push_back(name);
        table.headers.push_back(cell);
        table.units.push_back(si);
        factors.push_back(factor);
      }
      table.columns.resize(table.names.size());
      table.present.resize(table.names.size());
      have_header = true;
      continue;
    }
    const std::vector<std::string> cells = SplitCells(trimmed, table.delimiter);
    if (cells.size() != table.names.size()) {
      throw InputError(where + ": expected " + std::to_string(table.names.size()) + " cells (" +
                       table.ColumnList() + ", separated by " + DelimiterName(table.delimiter) +
                       "), found " + std::to_string(cells.size()));
    }
    for (size_t c = 0; c < cells.size(); ++c) {
      double value = 0.0;
      const bool has = !IsMissing(cells[c]);
      if (has) {
        std::string text = cells[c];
        if (dialect.decimal_comma) std::replace(text.begin(), text.end(), ',', '.');
        char* end = nullptr;
        value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') {
          const bool comma = text.find(',') != std::string::npos;
          throw InputError(where + ": column '" + table.headers[c] + "': not a number: '" + cells[c] +
                           "'" + (comma ? " (a decimal comma? give --decimal-comma)" : ""));
        }
        if (!std::isfinite(value))
          throw InputError(where + ": column '" + table.headers[c] + "': value must be finite, got '" +
                           cells[c] + "'");
      }
      table.columns[c].push_back(value);
      table.present[c].push_back(has ? 1 : 0);
    }
    table.lines.push_back(line_no);
  }
  if (!have_header) throw InputError(path + ": no header row");
  for (size_t c = 0; c < table.columns.size(); ++c)
    if (factors[c] != 1.0)
      for (double& v : table.columns[c]) v *= factors[c];
  return table;
}

namespace {

// The number of rows of `columns`, one per header name; std::logic_error otherwise.
size_t TableRows(const std::vector<std::string>& header, const std::vector<std::vector<double>>& columns) {
  if (columns.size() != header.size())
    throw std::logic_error("CSV table: " + std::to_string(columns.size()) + " columns for " +
                           std::to_string(header.size()) + " names");
  for (const std::vector<double>& c : columns)
    if (c.size() != columns.front().size()) throw std::logic_error("CSV table: columns of unequal length");
  return columns.empty() ? 0 : columns.front().size();
}

}  // namespace

std::string FormatCsv(const std::vector<std::string>& header,
                      const std::vector<std::vector<double>>& columns,
                      const std::vector<std::string>& comments) {
  const size_t rows = TableRows(header, columns);
  std::string out;
  AppendCsvPreamble(out, header, comments);
  std::vector<double> row(columns.size());
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < columns.size(); ++c) row[c] = columns[c][r];
    AppendCsvRow(out, row.data(), row.size());
  }
  return out;
}

void WriteCsv(const std::string& path, const std::vector<std::string>& header,
              const std::vector<std::vector<double>>& columns,
              const std::vector<std::string>& comments) {
  const size_t rows = TableRows(header, columns);
  CsvWriter writer(path, header, comments);
  std::vector<double> row(columns.size());
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < columns.size(); ++c) row[c] = columns[c][r];
    writer.Row(row.data());
  }
  writer.Commit();
}

}  // namespace maglev
