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

char* FormatCsvRow(char* out, const double* values, size_t n) {
  for (size_t c = 0; c < n; ++c) {
    if (c) *out++ = ',';
    out = FormatCsvNumber(out, values[c]);
  }
  *out++ = '\n';
  return out;
}

void AppendCsvRow(std::string& out, const double* values, size_t n) {
  const size_t used = out.size();
  out.resize(used + CsvRowMaxChars(n));
  out.resize(static_cast<size_t>(FormatCsvRow(&out[used], values, n) - out.data()));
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
  std::string preamble;
  AppendCsvPreamble(preamble, header, comments);
  file_->stream().write(preamble.data(), static_cast<std::streamsize>(preamble.size()));
  buffer_.resize(kFlushBytes + CsvRowMaxChars(columns_));
}

CsvWriter::~CsvWriter() = default;

void CsvWriter::Row(const double* values) {
  used_ = static_cast<size_t>(FormatCsvRow(&buffer_[used_], values, columns_) - buffer_.data());
  ++rows_;
  if (used_ >= kFlushBytes) Flush();
}

void CsvWriter::Flush() {
  file_->stream().write(buffer_.data(), static_cast<std::streamsize>(used_));
  used_ = 0;
}

void CsvWriter::Commit() {
  Flush();
  file_->Commit();
}

}  // namespace maglev
