// The CSV writer of every table the tool writes (traces, fitted and predicted traces, M(z)
// curves): each number in its shortest decimal form that reads back to the same double
// (std::to_chars), NaN as an empty cell ("not sampled"). Rows can be streamed to the file as
// they are computed (CsvWriter) or formatted into a string (AppendCsvRow, FormatCsv).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace maglev {

class AtomicFile;

// Room FormatCsvNumber needs: "-2.2250738585072014e-308" is 24 characters.
constexpr size_t kCsvNumberMaxChars = 32;

// Writes the shortest decimal text of `v` that strtod reads back bit for bit (fixed or
// scientific, whichever is shorter: "0.5", "1e-05", "-0", "5e-324"; ±inf as "inf"/"-inf"),
// nothing for a NaN. `out` must hold kCsvNumberMaxChars; returns the end of the text.
char* FormatCsvNumber(char* out, double v);

// The most characters a row of `n` numbers takes, with its separators and newline.
constexpr size_t CsvRowMaxChars(size_t n) { return n * (kCsvNumberMaxChars + 1) + 1; }
// Writes one row of `n` values, comma-separated, and a newline into `out` (room for
// CsvRowMaxChars(n)); returns the end.
char* FormatCsvRow(char* out, const double* values, size_t n);
// Appends one row to a string.
void AppendCsvRow(std::string& out, const double* values, size_t n);

// Appends `comments` as '#' lines and the header row.
void AppendCsvPreamble(std::string& out, const std::vector<std::string>& header,
                       const std::vector<std::string>& comments);

// A CSV file written row by row: '#' comment lines and the header at construction, then rows
// as they come, into the atomic temporary beside `path` (io/atomic_file.h), renamed onto
// `path` by Commit(). Destroyed without Commit() (an exception in the producer), it leaves no
// file. Memory is one buffer of ~64 kB whatever the number of rows.
class CsvWriter {
 public:
  // InputError if `path` cannot be opened for writing.
  CsvWriter(const std::string& path, const std::vector<std::string>& header,
            const std::vector<std::string>& comments = {});
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // One row of header.size() values.
  void Row(const double* values);
  size_t rows() const { return rows_; }
  // Flushes, closes and renames onto the path; InputError if writing failed.
  void Commit();

 private:
  void Flush();

  std::unique_ptr<AtomicFile> file_;
  size_t columns_ = 0, rows_ = 0;
  std::string buffer_;  // rows formatted since the last flush: buffer_[0, used_)
  size_t used_ = 0;
};

}  // namespace maglev
