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

bool IsComment(const std::string& trimmed) {
  return trimmed[0] == '#' || trimmed[0] == '%' || trimmed.compare(0, 2, "//") == 0;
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

// A units-row cell without its brackets: "[ms]" → "ms".
std::string Unbracket(const std::string& cell) {
  if (cell.size() >= 2 && ((cell.front() == '[' && cell.back() == ']') || (cell.front() == '(' && cell.back() == ')')))
    return Trim(cell.substr(1, cell.size() - 2));
  return cell;
}

bool AllDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Whether `s` (a sign already removed) is digits grouped by threes with `sep`: "1,234,567".
bool Grouped(std::string_view s, char sep) {
  const size_t first = s.find(sep);
  if (first == std::string_view::npos || first == 0 || first > 3 || !AllDigits(s.substr(0, first))) return false;
  size_t at = first;
  while (at < s.size()) {
    if (s[at] != sep || at + 4 > s.size() || !AllDigits(s.substr(at + 1, 3))) return false;
    at += 4;
  }
  return true;
}

// The UTF-8 text of code point `cp`.
void AppendUtf8(std::string& out, uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6)), out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12)), out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18)), out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F)), out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// The byte offset of the first byte that is not valid UTF-8, or npos.
size_t FirstInvalidUtf8(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const size_t n = b < 0x80 ? 0 : (b >= 0xC2 && b < 0xE0) ? 1 : (b >= 0xE0 && b < 0xF0) ? 2 : (b >= 0xF0 && b < 0xF5) ? 3 : 9;
    if (n == 9 || (n > 0 && i + n >= s.size())) return i;
    for (size_t k = 1; k <= n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return i;
    i += n + 1;
  }
  return std::string::npos;
}

int LineOf(const std::string& s, size_t offset) {
  return 1 + static_cast<int>(std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

// Days from 1970-01-01 to y-m-d of the proleptic Gregorian calendar (H. Hinnant's algorithm).
int64_t DaysFromCivil(int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}

// Reads `n` digits of `s` at `at` into `value`.
bool Digits(const std::string& s, size_t& at, size_t n, int64_t& value) {
  if (at + n > s.size() || !AllDigits(std::string_view(s).substr(at, n))) return false;
  value = std::stoll(s.substr(at, n));
  at += n;
  return true;
}

}  // namespace

std::string DecodeText(const std::string& bytes, TextEncoding encoding, const std::string& path, std::string* note) {
  note->clear();
  const auto u = [&](size_t i) { return static_cast<unsigned char>(bytes[i]); };
  if (bytes.size() >= 2 && ((u(0) == 0xFF && u(1) == 0xFE) || (u(0) == 0xFE && u(1) == 0xFF))) {
    // UTF-16 with its byte-order mark (Excel's "Unicode text"), surrogate pairs joined.
    const bool little = u(0) == 0xFF;
    std::string out;
    for (size_t i = 2; i + 1 < bytes.size(); i += 2) {
      uint32_t cp = little ? u(i) | (u(i + 1) << 8) : (u(i) << 8) | u(i + 1);
      if (cp >= 0xD800 && cp < 0xDC00 && i + 3 < bytes.size()) {
        const uint32_t lo = little ? u(i + 2) | (u(i + 3) << 8) : (u(i + 2) << 8) | u(i + 3);
        cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
        i += 2;
      }
      AppendUtf8(out, cp);
    }
    *note = path + ": read as UTF-16 (its byte-order mark)";
    return out;
  }
  std::string text = bytes.compare(0, 3, "\xEF\xBB\xBF") == 0 ? bytes.substr(3) : bytes;
  if (encoding == TextEncoding::kLatin1 || (encoding == TextEncoding::kAuto && FirstInvalidUtf8(text) != std::string::npos)) {
    const size_t bad = FirstInvalidUtf8(text);
    std::string out;
    for (char c : text) AppendUtf8(out, static_cast<unsigned char>(c));
    if (encoding == TextEncoding::kAuto)
      *note = path + ":" + std::to_string(LineOf(text, bad)) + ": not UTF-8; the file is read as Latin-1 "
              "(give --encoding utf-8 to refuse it instead)";
    return out;
  }
  if (const size_t bad = FirstInvalidUtf8(text); bad != std::string::npos) {
    char byte[8];
    std::snprintf(byte, sizeof byte, "%02X", static_cast<unsigned char>(text[bad]));
    throw InputError(path + ":" + std::to_string(LineOf(text, bad)) + ": byte 0x" + byte +
                     " is not UTF-8 (a Latin-1 file? give --encoding latin-1)");
  }
  return text;
}

std::optional<double> ParseCellNumber(const std::string& text, const CsvDialect& dialect, std::string* hint) {
  std::string s = text;
  std::string sign;
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) sign = s.substr(0, 1), s.erase(0, 1);
  const char decimal = dialect.decimal_comma ? ',' : '.';
  const size_t mark = s.find(decimal);
  const size_t exp = s.find_first_of("eE");
  // The integer part (before the decimal mark or exponent) may group its digits by threes.
  const size_t int_end = std::min(mark, exp);
  const std::string integer = s.substr(0, int_end), rest = int_end == std::string::npos ? "" : s.substr(int_end);
  std::string digits = integer;
  const char other = dialect.decimal_comma ? '.' : ',';
  const char separators[] = {dialect.thousands, other, '\'', ' '};
  for (char sep : separators) {
    if (sep == 0 || sep == decimal || integer.find(sep) == std::string::npos) continue;
    // Without a decimal mark "1,234" is 1.234 or 1234: refused unless the separator is given.
    const bool ambiguous = sep == ',' && !dialect.decimal_comma && mark == std::string::npos && dialect.thousands != ',';
    if (!Grouped(integer, sep) || ambiguous) {
      if (hint) {
        if (sep == ',' && !dialect.decimal_comma && Grouped(integer, ',') && rest.empty())
          *hint = " (a thousands separator, 1,234 = 1234? give --thousands-separator comma; a decimal comma, "
                  "1,234 = 1.234? give --decimal-comma)";
        else if (sep == ',' && !dialect.decimal_comma)
          *hint = " (a decimal comma? give --decimal-comma)";
        else if (sep == '.' && dialect.decimal_comma)
          *hint = " (a decimal point in a --decimal-comma file: its '.' can only group thousands, 1.234,5)";
      }
      return std::nullopt;
    }
    digits.erase(std::remove(digits.begin(), digits.end(), sep), digits.end());
    break;
  }
  std::string number = sign + digits + rest;
  if (dialect.decimal_comma) {
    if (number.find('.') != std::string::npos) {
      if (hint) *hint = " (a decimal point in a --decimal-comma file: its '.' can only group thousands, 1.234,5)";
      return std::nullopt;
    }
    std::replace(number.begin(), number.end(), ',', '.');
  }
  if (number.empty() || !(std::isdigit(static_cast<unsigned char>(number.back())) || number.back() == '.')) {
    // strtod would read "inf", "nan" and hex floats: refused as they are no lab number, except
    // that "inf" is named as not finite by the caller.
    const std::string low = Lower(number);
    if (low == "inf" || low == "-inf" || low == "+inf" || low == "infinity" || low == "-infinity")
      return HUGE_VAL;
    if (hint && !dialect.decimal_comma && text.find(',') != std::string::npos)
      *hint = " (a decimal comma? give --decimal-comma)";
    return std::nullopt;
  }
  char* end = nullptr;
  const double value = std::strtod(number.c_str(), &end);
  if (end == number.c_str() || *end != '\0' || number.find_first_of("xXpP") != std::string::npos) {
    if (hint && !dialect.decimal_comma && text.find(',') != std::string::npos)
      *hint = " (a decimal comma? give --decimal-comma)";
    return std::nullopt;
  }
  return value;
}

std::optional<int64_t> ParseDateTime(const std::string& text) {
  const std::string s = Trim(text);
  size_t at = 0;
  int64_t day_ns = 0, days = 0;
  bool has_date = false;
  int64_t y = 0, mo = 0, d = 0;
  if (s.size() >= 10 && (s[4] == '-' || s[4] == '/') && s[7] == s[4]) {
    if (!Digits(s, at, 4, y) || !(++at, Digits(s, at, 2, mo)) || !(++at, Digits(s, at, 2, d))) return std::nullopt;
    if (mo < 1 || mo > 12 || d < 1 || d > 31) return std::nullopt;
    days = DaysFromCivil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
    has_date = true;
    if (at == s.size()) return days * 86400000000000LL;
    if (s[at] != 'T' && s[at] != ' ') return std::nullopt;
    ++at;
  }
  int64_t h = 0, mi = 0, sec = 0;
  if (!Digits(s, at, 2, h) || at >= s.size() || s[at] != ':' || !(++at, Digits(s, at, 2, mi))) return std::nullopt;
  if (at < s.size() && s[at] == ':' && !(++at, Digits(s, at, 2, sec))) return std::nullopt;
  if (h > 24 || mi > 59 || sec > 60) return std::nullopt;
  day_ns = ((h * 60 + mi) * 60 + sec) * 1000000000LL;
  if (at < s.size() && (s[at] == '.' || s[at] == ',')) {
    ++at;
    int64_t scale = 100000000LL;
    const size_t from = at;
    while (at < s.size() && std::isdigit(static_cast<unsigned char>(s[at]))) {
      day_ns += (s[at] - '0') * scale;
      scale /= 10;
      ++at;
    }
    if (at == from) return std::nullopt;
  }
  int64_t zone_ns = 0;
  if (at < s.size() && has_date) {
    if (s[at] == 'Z' && at + 1 == s.size()) {
      ++at;
    } else if (s[at] == '+' || s[at] == '-') {
      const int64_t sign = s[at] == '+' ? 1 : -1;
      ++at;
      int64_t zh = 0, zm = 0;
      if (!Digits(s, at, 2, zh)) return std::nullopt;
      if (at < s.size() && s[at] == ':') ++at;
      if (at < s.size() && !Digits(s, at, 2, zm)) return std::nullopt;
      zone_ns = sign * (zh * 60 + zm) * 60 * 1000000000LL;
    }
  }
  if (at != s.size()) return std::nullopt;
  return days * 86400000000000LL + day_ns - zone_ns;
}

std::string CsvTable::Where(size_t r) const {
  return row_word.empty() ? file + ":" + std::to_string(lines[r]) : file + ": " + row_word + " " + std::to_string(lines[r]);
}

std::optional<size_t> CsvTable::Find(std::string_view name) const {
  if (AllDigits(name)) {  // a 1-based position
    if (name.size() > 9) return std::nullopt;
    const size_t at = static_cast<size_t>(std::stoul(std::string(name)));
    if (at >= 1 && at <= names.size()) return at - 1;
    return std::nullopt;
  }
  const std::string wanted = Lower(name);
  for (size_t c = 0; c < names.size(); ++c)
    if (!names[c].empty() && Lower(names[c]) == wanted) return c;
  for (size_t c = 0; c < headers.size(); ++c)
    if (Lower(headers[c]) == wanted) return c;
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
      throw InputError(Where(r) + ": column '" + headers[column] + "' is empty; it must be given on every row");
    if (r == 0 || columns[column][r] > columns[column][r - 1]) continue;
    const bool repeated = columns[column][r] == columns[column][r - 1];
    std::ostringstream os;
    os.precision(10);
    os << Where(r) << ": column '" << headers[column] << "' must be strictly increasing: " << columns[column][r]
       << (repeated ? " repeats the value of " : " follows ");
    if (!repeated) os << columns[column][r - 1] << " of ";
    os << (row_word.empty() ? "line " : row_word + " ") << lines[r - 1];
    if (names[column] == "t") os << (repeated ? " (a duplicated timestamp)" : " (time runs backwards)");
    throw InputError(os.str());
  }
}

void CsvTable::Rescale(size_t c, double factor, const std::string& si_unit) {
  for (double& v : columns[c]) v *= factor;
  units[c] = si_unit;
}

void CsvTable::AddColumn(const std::string& name, std::vector<double> values, std::vector<uint8_t> present_rows) {
  names.push_back(name);
  headers.push_back(name);
  units.emplace_back();
  unit_errors.emplace_back();
  epoch_ns.emplace_back();
  columns.push_back(std::move(values));
  present.push_back(std::move(present_rows));
}

CsvTable ParseCsvLines(const std::string& path, const std::vector<TextLine>& text_lines, const CsvDialect& dialect) {
  if (dialect.decimal_comma && dialect.delimiter == ',')
    throw InputError(path + ": a decimal comma needs another delimiter than ','");
  CsvTable table;
  table.file = path;
  bool have_header = false, units_checked = false;
  std::vector<double> factors;                    // per column: SI value = factor × written value
  std::vector<std::vector<int64_t>> stamps;       // per date-time column: its ns at each row
  size_t width = 0;
  auto start_columns = [&](size_t n) {
    width = n;
    table.columns.resize(n);
    table.present.resize(n);
    table.units.resize(n);
    table.unit_errors.resize(n);
    table.epoch_ns.resize(n);
    factors.resize(n, 1.0);
    stamps.resize(n);
  };
  auto read_header = [&](const std::vector<std::string>& raw, const std::string& where, const std::string& trimmed) {
    std::vector<std::string> cells = raw;
    while (cells.size() > 1 && cells.back().empty()) cells.pop_back();  // trailing empty columns
    start_columns(cells.size());
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string& cell = cells[c];
      if (cell.empty()) {
        if (cells.size() == 1)
          throw InputError(where + ": empty header (the header read with delimiter " +
                           DelimiterName(table.delimiter) + ": '" + trimmed + "')");
        table.names.emplace_back();  // unnamed: only by position
        table.headers.push_back("(column " + std::to_string(c + 1) + ")");
        continue;
      }
      const auto [name, unit] = SplitUnit(cell);
      if (table.Find(name) && !AllDigits(name))
        throw InputError(where + ": duplicate column '" + name + "' (names are matched ignoring case; map one "
                         "by position, --columns <column>=" + std::to_string(c + 1) + ")");
      if (!unit.empty()) {
        if (const std::optional<UnitScale> scale = ParseUnit(unit)) {
          factors[c] = scale->factor;
          table.units[c] = scale->si;
        } else {
          const std::string why = where + ": column '" + cell + "': unknown unit '" + unit + "' (known: " +
                                  KnownUnits() + "; give its unit with --columns <column>=" + cell + ":<unit>)";
          if (!dialect.defer_unit_errors) throw InputError(why);
          table.unit_errors[c] = why;
        }
      }
      table.names.push_back(name);
      table.headers.push_back(cell);
    }
  };
  auto is_value = [&](const std::string& cell) {
    return IsMissing(cell) || ParseCellNumber(cell, dialect, nullptr) || ParseDateTime(cell);
  };
  for (const TextLine& text_line : text_lines) {
    const int line_no = text_line.number;
    const std::string trimmed = Trim(text_line.text, !have_header || table.delimiter != '\t');
    if (trimmed.empty() || IsComment(trimmed)) continue;
    const std::string where = path + ":" + std::to_string(line_no);
    if (!have_header) {
      table.delimiter = dialect.delimiter ? dialect.delimiter : DetectDelimiter(trimmed, dialect.decimal_comma);
      const std::vector<std::string> cells = SplitCells(trimmed, table.delimiter);
      const bool numbers = std::all_of(cells.begin(), cells.end(), is_value) &&
                           std::any_of(cells.begin(), cells.end(), [](const std::string& c) { return !IsMissing(c); });
      have_header = true;
      if (!dialect.no_header && !numbers) {
        read_header(cells, where, trimmed);
        continue;
      }
      // No header: the columns are named by their positions, this line is the first row.
      table.headerless = true;
      units_checked = true;
      std::vector<std::string> kept = cells;
      while (kept.size() > 1 && kept.back().empty()) kept.pop_back();
      start_columns(kept.size());
      for (size_t c = 0; c < kept.size(); ++c) {
        table.names.emplace_back();
        table.headers.push_back("column " + std::to_string(c + 1));
      }
    }
    std::vector<std::string> cells = SplitCells(trimmed, table.delimiter);
    if (!units_checked) {
      // A units row under the header (an Excel or DAQ export): no cell a number, one a unit.
      units_checked = true;
      const bool any_value = std::any_of(cells.begin(), cells.end(), [&](const std::string& c) {
        return !c.empty() && is_value(c);
      });
      const bool any_unit = std::any_of(cells.begin(), cells.end(), [](const std::string& c) {
        return !c.empty() && ParseUnit(Unbracket(c)).has_value();
      });
      if (!any_value && any_unit) {
        for (size_t c = 0; c < std::min(cells.size(), width); ++c) {
          if (cells[c].empty()) continue;
          const std::string unit = Unbracket(cells[c]);
          const std::optional<UnitScale> scale = ParseUnit(unit);
          if (!scale) {
            const std::string why = where + ": the units row: column '" + table.headers[c] + "': unknown unit '" + unit +
                                    "' (known: " + KnownUnits() + "; give its unit with --columns <column>=" +
                                    table.headers[c] + ":<unit>)";
            if (!dialect.defer_unit_errors) throw InputError(why);
            table.unit_errors[c] = why;
            continue;
          }
          if (!table.units[c].empty() && (table.units[c] != scale->si || factors[c] != scale->factor))
            throw InputError(where + ": the units row gives column '" + table.headers[c] + "' the unit '" + unit +
                             "', but its header has another");
          factors[c] = scale->factor;
          table.units[c] = scale->si;
        }
        table.notes.push_back(where + ": read as the units row");
        continue;
      }
    }
    if (cells.size() > width) {  // trailing empty cells (an Excel export's empty columns)
      const bool extra_empty = std::all_of(cells.begin() + static_cast<std::ptrdiff_t>(width), cells.end(),
                                           [](const std::string& c) { return c.empty(); });
      if (extra_empty) cells.resize(width);
    }
    if (cells.size() != width) {
      throw InputError(where + ": expected " + std::to_string(width) + " cells (" + table.ColumnList() +
                       ", separated by " + DelimiterName(table.delimiter) + "), found " + std::to_string(cells.size()) +
                       (dialect.delimiter ? "" : "; give --delimiter if the separator is another"));
    }
    for (size_t c = 0; c < cells.size(); ++c) {
      double value = 0.0;
      const bool has = !IsMissing(cells[c]);
      if (has) {
        std::string hint;
        const std::optional<double> number = ParseCellNumber(cells[c], dialect, &hint);
        const std::optional<int64_t> stamp = number ? std::nullopt : ParseDateTime(cells[c]);
        const bool dated = table.epoch_ns[c].has_value();
        if (number && !dated) {
          value = *number;
          if (!std::isfinite(value))
            throw InputError(where + ": column '" + table.headers[c] + "': value must be finite, got '" + cells[c] + "'");
        } else if (stamp) {
          if (!dated) {
            if (std::any_of(table.present[c].begin(), table.present[c].end(), [](uint8_t p) { return p != 0; }))
              throw InputError(where + ": column '" + table.headers[c] + "': a date-time '" + cells[c] + "' among numbers");
            table.epoch_ns[c] = *stamp;
            stamps[c].assign(table.present[c].size(), 0);
          }
          stamps[c].push_back(*stamp);
        } else if (dated) {
          throw InputError(where + ": column '" + table.headers[c] + "': not a date-time like the rows before: '" +
                           cells[c] + "'");
        } else {
          throw InputError(where + ": column '" + table.headers[c] + "': not a number: '" + cells[c] + "'" + hint);
        }
      } else if (table.epoch_ns[c]) {
        stamps[c].push_back(0);
      }
      table.columns[c].push_back(value);
      table.present[c].push_back(has ? 1 : 0);
    }
    table.lines.push_back(line_no);
  }
  if (!have_header) throw InputError(path + ": no header row and no data (the file holds no table)");
  for (size_t c = 0; c < table.columns.size(); ++c) {
    if (table.epoch_ns[c]) {
      // Seconds from the first row, exactly from the integer ns.
      for (size_t r = 0; r < table.rows(); ++r)
        table.columns[c][r] = table.present[c][r] ? static_cast<double>(stamps[c][r] - *table.epoch_ns[c]) * 1e-9 : 0.0;
      table.units[c] = "s";
      continue;
    }
    if (factors[c] != 1.0)
      for (double& v : table.columns[c]) v *= factors[c];
  }
  return table;
}

CsvTable ReadCsv(const std::string& path, const CsvDialect& dialect) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  std::string note;
  const std::string text = DecodeText(bytes.str(), dialect.encoding, path, &note);
  std::vector<TextLine> lines;
  std::istringstream ss(text);
  std::string line;
  for (int n = 1; std::getline(ss, line); ++n) lines.push_back({n, line});
  CsvTable table = ParseCsvLines(path, lines, dialect);
  if (!note.empty()) table.notes.insert(table.notes.begin(), note);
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
