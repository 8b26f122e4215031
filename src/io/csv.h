// CSV tables as labs write them: a header row (or none: columns by position), an optional
// units row under it, comment lines ('#', '%', '//'), numeric or date-time cells; separators
// `,` `;` or tab (detected from the header, or given), a decimal comma when asked, thousands
// separators where unambiguous, a UTF-8 BOM, UTF-16 with its BOM, Latin-1 text (detected, or
// declared), CRLF, quoted cells, trailing empty columns; header names matched
// case-insensitively, with a unit in brackets or parentheses (`t [ms]`, `i1 (mA)`) converted to
// SI; a missing value (an empty cell, NaN, -, NA) meaning "not sampled at this row" (a 120 fps
// camera beside a 5 kHz current probe). The same table also carries a .mat or .lvm file's
// columns (io/mat_file.h, io/lvm_file.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace maglev {

// How the bytes of a text file are decoded.
enum class TextEncoding { kAuto, kUtf8, kLatin1 };

struct CsvDialect {
  char delimiter = 0;          // ',', ';' or '\t'; 0: the most frequent of them in the header
  bool decimal_comma = false;  // "3,14" is 3.14 (the delimiter then cannot be ','); '.' groups thousands
  // The thousands separator: 0 = only where unambiguous ("1,234.5" without, "1.234,5" with a
  // decimal comma; "1'234" and "1 234" always), else ',' '.' '\'' or ' ' for every cell.
  char thousands = 0;
  // kAuto: UTF-8 (a BOM or valid UTF-8), UTF-16 with a BOM, else Latin-1 (with a note).
  TextEncoding encoding = TextEncoding::kAuto;
  // No header row: the columns are named by position (1, 2, ...). Without it, a first row of
  // numbers is taken as no header too.
  bool no_header = false;
  // An unknown unit in a header is recorded (CsvTable::unit_errors) instead of refused: the
  // trace reader refuses it only for a column it uses and that --columns gives no unit.
  bool defer_unit_errors = false;
};

struct CsvTable {
  std::string file;
  std::vector<std::string> names;                  // header names without their units ("" headerless)
  std::vector<std::string> headers;                // the header cells as written ("column 3" headerless)
  std::vector<std::string> units;                  // SI unit of each column's values; "" if none given
  std::vector<std::string> unit_errors;            // per column: why its header's unit is refused, or ""
  std::vector<std::vector<double>> columns;        // columns[c][row], in SI; 0 where absent
  std::vector<std::vector<uint8_t>> present;       // present[c][row]: 1 if the cell had a value
  // A date-time column (ISO 8601 "2026-03-01T10:00:00.125", or a time of day "10:00:00.125"):
  // its values are seconds from `epoch_ns[c]`, the first row's time [ns since 1970 UTC, or since
  // midnight for a time of day]; nullopt for a numeric column.
  std::vector<std::optional<int64_t>> epoch_ns;
  std::vector<int> lines;                          // 1-based file line (or row) of each row
  char delimiter = ',';                            // the one used
  bool headerless = false;                         // the columns are named by position
  std::string row_word;                            // "": rows are text lines ("f:12"); "row": "f: row 12"
  std::vector<std::string> notes;                  // what the reader assumed (an encoding, a units row)

  size_t rows() const { return lines.size(); }
  // "file:line" of row r (or "file: row r" for a file without text lines).
  std::string Where(size_t r) const;
  // The column named `name` (its name or its header as written, case-insensitively), or at the
  // 1-based position `name` ("3").
  std::optional<size_t> Find(std::string_view name) const;
  // Column index; an InputError naming the file and listing the columns found if it is missing.
  size_t Require(std::string_view name) const;
  // The columns found, as written: "t [ms], v, i1".
  std::string ColumnList() const;
  // The column's values at the rows where it is present, and those rows' `t`, say.
  std::vector<double> Values(size_t column) const;
  // InputError naming the lines unless the column is present in every row and strictly
  // increasing (a repeated value is named a duplicate).
  void RequireStrictlyIncreasing(size_t column) const;
  // Scales column `c` (already in SI or unitless) by `factor` and records its SI unit.
  void Rescale(size_t c, double factor, const std::string& si_unit);
  // Appends a column (all rows) named `name`.
  void AddColumn(const std::string& name, std::vector<double> values, std::vector<uint8_t> present_rows);
};

// Reads a CSV file. Errors (no header, a duplicate column name, an unknown unit, a row with the
// wrong number of cells, a non-numeric or infinite cell, an undecodable byte) name the file,
// the line and the column, and the option that reads the file where one does.
CsvTable ReadCsv(const std::string& path, const CsvDialect& dialect = {});

// One line of a decoded text file and its 1-based number.
struct TextLine {
  int number = 0;
  std::string text;
};
// ReadCsv on lines already decoded (a segment of a LabVIEW file, io/lvm_file.h); `path` names
// the file in messages.
CsvTable ParseCsvLines(const std::string& path, const std::vector<TextLine>& lines, const CsvDialect& dialect);

// The text of `bytes` (a file's content) as UTF-8 in `encoding`; kAuto as CsvDialect says.
// `note` gets what was assumed ("" for UTF-8). InputError naming `path` and the line of the
// first invalid byte for kUtf8 on text that is not UTF-8.
std::string DecodeText(const std::string& bytes, TextEncoding encoding, const std::string& path,
                       std::string* note);

// `text` as a number under `dialect` (its decimal mark and thousands separator), or nullopt;
// `hint` (may be null) gets why a number-like text is refused and the option that reads it.
std::optional<double> ParseCellNumber(const std::string& text, const CsvDialect& dialect, std::string* hint);

// "2026-03-01T10:00:00.125Z", "2026-03-01 10:00:00,125+01:00", "10:00:00.125": ns since 1970
// UTC (a date without a zone is taken as UTC), or since midnight for a time of day; nullopt for
// anything else.
std::optional<int64_t> ParseDateTime(const std::string& text);

// The text of a CSV file: `comments` as '#' lines, `header`, then the rows (each
// `header.size()` values in their shortest round-trip form, io/csv_writer.h; a NaN is written
// as an empty cell, "not sampled"). std::logic_error unless there is one column per name, all
// of the same length.
std::string FormatCsv(const std::vector<std::string>& header,
                      const std::vector<std::vector<double>>& columns,
                      const std::vector<std::string>& comments = {});

// FormatCsv written atomically, row by row (io/csv_writer.h): the file appears complete or
// not at all.
void WriteCsv(const std::string& path, const std::vector<std::string>& header,
              const std::vector<std::vector<double>>& columns,
              const std::vector<std::string>& comments = {});

}  // namespace maglev
