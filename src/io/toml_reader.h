// Strict reading of a TOML section: every key is either read or reported as unknown, and
// every error names the file, the line, the dotted key and what is wrong.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace maglev {

class TomlSection {
 public:
  // Parses `path`; a syntax error becomes an InputError with file, line and column.
  static TomlSection ParseFile(const std::string& path);

  // Required keys. Missing, wrong type or (for Positive) a value <= 0 is an InputError.
  double Number(std::string_view key);
  double Positive(std::string_view key);
  int64_t Integer(std::string_view key);
  std::string String(std::string_view key);

  // A required number in [lo, hi] (`unit` in the message): missing, non-finite or outside is
  // an InputError naming the range. For physically meaningful bounds of a model file.
  double InRange(std::string_view key, double lo, double hi, std::string_view unit);
  std::optional<double> OptionalInRange(std::string_view key, double lo, double hi, std::string_view unit);

  std::optional<double> OptionalNumber(std::string_view key);
  std::optional<double> OptionalPositive(std::string_view key);
  std::optional<int64_t> OptionalInteger(std::string_view key);
  std::optional<std::string> OptionalString(std::string_view key);

  bool Has(std::string_view key) const;
  // A required sub-table, or an optional one.
  TomlSection Section(std::string_view key);
  std::optional<TomlSection> OptionalSection(std::string_view key);

  // An array of tables ([[key]]), each a section "key[1].", ...; absent: empty.
  std::vector<TomlSection> Tables(std::string_view key);
  // An array of strings (a single string is an array of one); absent: empty.
  std::vector<std::string> Strings(std::string_view key);
  // An array of numbers (a single number is an array of one); absent: empty.
  std::vector<double> Numbers(std::string_view key);

  // Throws an InputError for the first key that was never read (an unknown key), suggesting
  // the closest key the reader asked for. Call after reading everything a section may hold.
  void Finish() const;

  // "file:line: key 'circuit.R1': <what>" for a key of this section.
  [[nodiscard]] std::string Where(std::string_view key) const;
  [[noreturn]] void Fail(std::string_view key, std::string_view what) const;

  const std::string& file() const { return *file_; }
  // A path relative to the directory of this file (absolute paths are kept).
  std::string ResolvePath(const std::string& relative) const;

 private:
  TomlSection(std::shared_ptr<const void> document, const toml::table* table,
              std::shared_ptr<const std::string> file, std::string prefix);
  std::string Dotted(std::string_view key) const;
  // A required key that is absent: if the table holds an unread key a few edits away (a
  // misspelling), the error names that key; else "missing (required)".
  [[noreturn]] void FailMissing(std::string_view key) const;
  // The key of `candidates` closest to `key` by edit distance, if it is plausibly a misspelling.
  static std::optional<std::string> Closest(std::string_view key, const std::set<std::string, std::less<>>& candidates);

  std::shared_ptr<const void> document_;  // keeps the parsed document alive
  const toml::table* table_;
  std::shared_ptr<const std::string> file_;
  std::string prefix_;  // "" for the root, "circuit." for [circuit]
  mutable std::set<std::string, std::less<>> read_;
  std::set<std::string, std::less<>> asked_;  // every key the reader asked for, present or not
};

}  // namespace maglev
