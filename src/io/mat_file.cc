#include "io/mat_file.h"

#include <matio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "common/errors.h"

namespace maglev {
namespace {

struct MatColumn {
  std::string name;
  std::vector<double> values;
};

// libmatio reports through a logger, by default to stderr: its messages are kept for the
// error that names the file instead.
thread_local std::string mat_log;
void KeepMatMessage(int /*level*/, char* message) {
  if (message == nullptr || !mat_log.empty()) return;  // the first says what went wrong
  mat_log = message;
  for (char& c : mat_log)
    if (c == '\n') c = ' ';
  if (mat_log.size() > 200) mat_log = mat_log.substr(0, 200) + "...";
}

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Element k of a numeric variable's data as a double; false for a class that is not numeric.
bool Element(const matvar_t* v, size_t k, double* out) {
  switch (v->class_type) {
    case MAT_C_DOUBLE: *out = static_cast<const double*>(v->data)[k]; return true;
    case MAT_C_SINGLE: *out = static_cast<const float*>(v->data)[k]; return true;
    case MAT_C_INT8: *out = static_cast<const int8_t*>(v->data)[k]; return true;
    case MAT_C_UINT8: *out = static_cast<const uint8_t*>(v->data)[k]; return true;
    case MAT_C_INT16: *out = static_cast<const int16_t*>(v->data)[k]; return true;
    case MAT_C_UINT16: *out = static_cast<const uint16_t*>(v->data)[k]; return true;
    case MAT_C_INT32: *out = static_cast<const int32_t*>(v->data)[k]; return true;
    case MAT_C_UINT32: *out = static_cast<const uint32_t*>(v->data)[k]; return true;
    case MAT_C_INT64: *out = static_cast<double>(static_cast<const int64_t*>(v->data)[k]); return true;
    case MAT_C_UINT64: *out = static_cast<double>(static_cast<const uint64_t*>(v->data)[k]); return true;
    default: return false;
  }
}

// The columns of variable `v` named `name` (a struct's fields recursively, to a depth of 8).
void Collect(const matvar_t* v, const std::string& name, int depth, std::vector<MatColumn>* out,
             std::vector<std::string>* notes, const std::string& path) {
  if (v == nullptr || v->rank < 1 || v->dims == nullptr) return;
  size_t numel = 1;
  for (int k = 0; k < v->rank; ++k) numel *= v->dims[k];
  if (v->class_type == MAT_C_STRUCT) {
    if (numel != 1 || depth > 8) {
      notes->push_back(path + ": '" + name + "' is a struct array (or nested too deep); ignored");
      return;
    }
    const unsigned n = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(v));
    char* const* fields = Mat_VarGetStructFieldnames(v);
    for (unsigned f = 0; f < n && fields; ++f)
      if (fields[f])
        Collect(Mat_VarGetStructFieldByName(const_cast<matvar_t*>(v), fields[f], 0), name + "." + fields[f], depth + 1,
                out, notes, path);
    return;
  }
  double probe = 0.0;
  if (v->data == nullptr || numel == 0 || v->isComplex || v->rank != 2 || !Element(v, 0, &probe)) {
    notes->push_back(path + ": '" + name + "' is not a real numeric vector or matrix; ignored");
    return;
  }
  if (v->nbytes < numel * static_cast<size_t>(std::max(v->data_size, 1))) {
    notes->push_back(path + ": '" + name + "' holds fewer bytes than its size; ignored");
    return;
  }
  const size_t rows = v->dims[0], cols = v->dims[1];
  if (rows == 1 || cols == 1) {
    MatColumn c{name, std::vector<double>(numel)};
    for (size_t k = 0; k < numel; ++k) Element(v, k, &c.values[k]);
    out->push_back(std::move(c));
    return;
  }
  // A matrix: MATLAB stores it column by column; the samples run along its longer dimension.
  const bool by_columns = rows >= cols;
  const size_t channels = by_columns ? cols : rows, samples = by_columns ? rows : cols;
  if (!by_columns)
    notes->push_back(path + ": '" + name + "' (" + std::to_string(rows) + "x" + std::to_string(cols) +
                     "): its rows are the channels " + name + "[1].." + name + "[" + std::to_string(rows) + "]");
  for (size_t j = 0; j < channels; ++j) {
    MatColumn c{name + "[" + std::to_string(j + 1) + "]", std::vector<double>(samples)};
    for (size_t i = 0; i < samples; ++i) Element(v, by_columns ? j * rows + i : i * rows + j, &c.values[i]);
    out->push_back(std::move(c));
  }
}

}  // namespace

bool IsMatFile(const std::string& path) {
  const size_t dot = path.rfind('.');
  if (dot != std::string::npos && Lower(path.substr(dot)) == ".mat") return true;
  std::ifstream in(path, std::ios::binary);
  char head[6] = {};
  in.read(head, 6);
  return std::string(head, 6) == "MATLAB";
}

CsvTable ReadMatTable(const std::string& path, const std::vector<std::string>& wanted) {
  mat_log.clear();
  Mat_LogInitFunc("maglev", KeepMatMessage);
  std::unique_ptr<mat_t, MatCloser> mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat)
    throw InputError(path + ": not a MATLAB .mat file libmatio can read (v4, v5 or v7.3)" +
                     (mat_log.empty() ? std::string() : ": " + mat_log));
  std::vector<std::string> names;
  while (true) {
    std::unique_ptr<matvar_t, VarFreer> info(Mat_VarReadNextInfo(mat.get()));
    if (!info) break;
    if (info->name) names.emplace_back(info->name);
    if (names.size() > 10000) break;
  }
  CsvTable table;
  table.file = path;
  table.row_word = "row";
  std::vector<MatColumn> columns;
  for (const std::string& name : names) {
    std::unique_ptr<matvar_t, VarFreer> v(Mat_VarRead(mat.get(), name.c_str()));
    if (!v) {
      table.notes.push_back(path + ": variable '" + name + "' cannot be read; ignored" + (mat_log.empty() ? "" : " (" + mat_log + ")"));
      continue;
    }
    Collect(v.get(), name, 0, &columns, &table.notes, path);
  }
  if (columns.empty())
    throw InputError(path + ": no numeric vector or matrix in the file (its variables: " +
                     [&] { std::string s; for (const auto& n : names) s += (s.empty() ? "" : ", ") + n; return s.empty() ? "none" : s; }() +
                     ")" + (mat_log.empty() ? "" : "; libmatio: " + mat_log));
  // The table's length: that of the first wanted column found, else the most common one.
  size_t length = 0;
  for (const std::string& w : wanted) {
    const auto it = std::find_if(columns.begin(), columns.end(), [&](const MatColumn& c) { return Lower(c.name) == Lower(w); });
    if (it != columns.end()) {
      length = it->values.size();
      break;
    }
  }
  if (length == 0) {
    std::map<size_t, size_t> count;
    for (const MatColumn& c : columns) ++count[c.values.size()];
    for (const auto& [n, k] : count)
      if (length == 0 || k >= count[length]) length = n;
  }
  for (MatColumn& c : columns) {
    if (c.values.size() != length) {
      const bool is_wanted = std::any_of(wanted.begin(), wanted.end(), [&](const std::string& w) { return Lower(w) == Lower(c.name); });
      const std::string what = "'" + c.name + "' has " + std::to_string(c.values.size()) + " values, the table's other columns " +
                               std::to_string(length);
      if (is_wanted)
        throw InputError(path + ": " + what + ": one table has one row per sample; a channel sampled at its own rate "
                         "goes in a file of its own with its own time vector, read with --trace a.mat+b.mat");
      table.notes.push_back(path + ": " + what + "; ignored");
      continue;
    }
    std::vector<uint8_t> present(length, 1);
    for (size_t r = 0; r < length; ++r) {
      if (std::isnan(c.values[r])) present[r] = 0, c.values[r] = 0.0;
      else if (!std::isfinite(c.values[r]))
        throw InputError(path + ": row " + std::to_string(r + 1) + ": column '" + c.name + "': value must be finite, got " +
                         (c.values[r] > 0 ? "Inf" : "-Inf"));
    }
    if (table.Find(c.name)) {
      table.notes.push_back(path + ": '" + c.name + "' appears twice (names are matched ignoring case); the second ignored");
      continue;
    }
    table.AddColumn(c.name, std::move(c.values), std::move(present));
  }
  for (size_t r = 0; r < length; ++r) table.lines.push_back(static_cast<int>(r + 1));
  return table;
}

}  // namespace maglev
