#include "io/csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/errors.h"
#include "io/atomic_file.h"

namespace maglev {
namespace {

std::string Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(b, e - b));
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream is(line);
  while (std::getline(is, cell, ',')) cells.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

std::optional<size_t> CsvTable::Find(std::string_view name) const {
  for (size_t c = 0; c < names.size(); ++c)
    if (names[c] == name) return c;
  return std::nullopt;
}

size_t CsvTable::Require(std::string_view name) const {
  auto c = Find(name);
  if (!c) throw InputError(file + ": missing column '" + std::string(name) + "'");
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
      throw InputError(file + ":" + std::to_string(lines[r]) + ": column '" + names[column] +
                       "' is empty; it must be given on every row");
    if (r > 0 && !(columns[column][r] > columns[column][r - 1]))
      throw InputError(file + ":" + std::to_string(lines[r]) + ": column '" + names[column] +
                       "' must be strictly increasing (" + std::to_string(columns[column][r]) +
                       " follows " + std::to_string(columns[column][r - 1]) + ")");
  }
}

CsvTable ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open file");
  CsvTable table;
  table.file = path;
  std::string line;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    std::vector<std::string> cells = SplitCells(trimmed);
    const std::string where = path + ":" + std::to_string(line_no);
    if (!have_header) {
      for (const auto& name : cells) {
        if (name.empty()) throw InputError(where + ": empty column name in header");
        if (table.Find(name)) throw InputError(where + ": duplicate column '" + name + "'");
        table.names.push_back(name);
      }
      table.columns.resize(cells.size());
      table.present.resize(cells.size());
      have_header = true;
      continue;
    }
    if (cells.size() != table.names.size()) {
      throw InputError(where + ": expected " + std::to_string(table.names.size()) +
                       " cells, found " + std::to_string(cells.size()));
    }
    for (size_t c = 0; c < cells.size(); ++c) {
      double value = 0.0;
      bool has = !cells[c].empty();
      if (has) {
        char* end = nullptr;
        value = std::strtod(cells[c].c_str(), &end);
        if (end == cells[c].c_str() || *end != '\0')
          throw InputError(where + ": column '" + table.names[c] + "': not a number: '" +
                           cells[c] + "'");
        if (!std::isfinite(value))
          throw InputError(where + ": column '" + table.names[c] + "': value must be finite, got '" +
                           cells[c] + "'");
      }
      table.columns[c].push_back(value);
      table.present[c].push_back(has ? 1 : 0);
    }
    table.lines.push_back(line_no);
  }
  if (!have_header) throw InputError(path + ": no header row");
  return table;
}

void WriteCsv(const std::string& path, const std::vector<std::string>& header,
              const std::vector<std::vector<double>>& columns,
              const std::vector<std::string>& comments) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  for (const auto& c : comments) out << "# " << c << "\n";
  for (size_t c = 0; c < header.size(); ++c) out << (c ? "," : "") << header[c];
  out << "\n";
  const size_t rows = columns.empty() ? 0 : columns[0].size();
  char buf[64];
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < columns.size(); ++c) {
      out << (c ? "," : "");
      if (std::isnan(columns[c][r])) continue;  // an empty cell: not sampled here
      std::snprintf(buf, sizeof buf, "%.17g", columns[c][r]);
      out << buf;
    }
    out << "\n";
  }
  file.Commit();
}

}  // namespace maglev
