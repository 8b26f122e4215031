// CSV tables: a header row, '#' comment lines, numeric cells, an empty cell meaning
// "not sampled at this row" (a 120 fps camera beside a 5 kHz current probe).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace maglev {

struct CsvTable {
  std::string file;
  std::vector<std::string> names;                  // header, in file order
  std::vector<std::vector<double>> columns;        // columns[c][row]; 0 where absent
  std::vector<std::vector<uint8_t>> present;       // present[c][row]: 1 if the cell had a value
  std::vector<int> lines;                          // 1-based file line of each row

  size_t rows() const { return lines.size(); }
  std::optional<size_t> Find(std::string_view name) const;
  // Column index; an InputError naming the file if the column is missing.
  size_t Require(std::string_view name) const;
  // The column's values at the rows where it is present, and those rows' `t`, say.
  std::vector<double> Values(size_t column) const;
  // InputError unless the column is present in every row and strictly increasing.
  void RequireStrictlyIncreasing(size_t column) const;
};

// Reads a numeric CSV file. Errors (no header, a duplicate column, a row with the wrong
// number of cells, a non-numeric, NaN or infinite cell) name the file, the line and the column.
CsvTable ReadCsv(const std::string& path);

// Writes `header` and the rows (each `header.size()` values, printed with 17 significant
// digits; a NaN is written as an empty cell, "not sampled") atomically: the file appears complete or not at all.
void WriteCsv(const std::string& path, const std::vector<std::string>& header,
              const std::vector<std::vector<double>>& columns,
              const std::vector<std::string>& comments = {});

}  // namespace maglev
