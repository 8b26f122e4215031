#include "io/csv_writer.h"

#include <charconv>
#include <cmath>

#include "io/atomic_file.h"

namespace maglev {
namespace {

constexpr size_t kFlushBytes = 1 << 16;

}  // namespace

char* FormatCsvNumber(char* out, double v) {
  if (std::isnan(v)) return out;  // an empty cell: not sampled here
  // Without a format, to_chars gives the shortest representation that round-trips (C++17
  // [charconv.to.chars]; GCC 12 implements it with Ryu), fixed or scientific as is shorter.
  return std::to_chars(out, out + kCsvNumberMaxChars, v).ptr;
}

void AppendCsvRow(std::string& out, const double* values, size_t n) {
  char buf[kCsvNumberMaxChars];
  for (size_t c = 0; c < n; ++c) {
    if (c) out.push_back(',');
    out.append(buf, FormatCsvNumber(buf, values[c]));
  }
  out.push_back('\n');
}

void AppendCsvPreamble(std::string& out, const std::vector<std::string>& header,
                       const std::vector<std::string>& comments) {
  for (const std::string& c : comments) out += "# " + c + "\n";
  for (size_t c = 0; c < header.size(); ++c) out += (c ? "," : "") + header[c];
  out += "\n";
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header,
                     const std::vector<std::string>& comments)
    : file_(std::make_unique<AtomicFile>(path)), columns_(header.size()) {
  buffer_.reserve(kFlushBytes + 64 * kCsvNumberMaxChars);
  AppendCsvPreamble(buffer_, header, comments);
}

CsvWriter::~CsvWriter() = default;

void CsvWriter::Row(const double* values) {
  AppendCsvRow(buffer_, values, columns_);
  ++rows_;
  if (buffer_.size() >= kFlushBytes) Flush();
}

void CsvWriter::Flush() {
  file_->stream().write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
}

void CsvWriter::Commit() {
  Flush();
  file_->Commit();
}

}  // namespace maglev
