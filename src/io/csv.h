// CSV tables as labs write them: a header row, '#' comment lines, numeric cells; separators
// `,` `;` or tab (detected from the header, or given), a decimal comma when asked, a UTF-8
// BOM, CRLF, quoted cells; header names matched case-insensitively, with a unit in brackets or
// parentheses (`t [ms]`, `i1 (mA)`) converted to SI; a missing value (an empty cell, NaN, -,
// NA) meaning "not sampled at this row" (a 120 fps camera beside a 5 kHz current probe).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace maglev {

struct CsvDialect {
  char delimiter = 0;          // ',', ';' or '\t'; 0: the most frequent of them in the header
  bool decimal_comma = false;  // "3,14" is 3.14 (the delimiter then cannot be ',')
};

struct CsvTable {
  std::string file;
  std::vector<std::string> names;                  // header names without their units
  std::vector<std::string> headers;                // the header cells as written
  std::vector<std::string> units;                  // SI unit of each column's values; "" if none given
  std::vector<std::vector<double>> columns;        // columns[c][row], in SI; 0 where absent
  std::vector<std::vector<uint8_t>> present;       // present[c][row]: 1 if the cell had a value
  std::vector<int> lines;                          // 1-based file line of each row
  char delimiter = ',';                            // the one used

  size_t rows() const { return lines.size(); }
  // The column named `name`, case-insensitively.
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
};

// Reads a numeric CSV file. Errors (no header, an empty or duplicate column name, an unknown
// unit, a row with the wrong number of cells, a non-numeric or infinite cell) name the file,
// the line and the column.
CsvTable ReadCsv(const std::string& path, const CsvDialect& dialect = {});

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
