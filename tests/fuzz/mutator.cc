#include "fuzz/mutator.h"

#include <cctype>
#include <cstdlib>
#include <iterator>
#include <optional>
#include <random>
#include <regex>
#include <string_view>
#include <vector>

namespace maglev::fuzz {
namespace {

// Values that break readers which trust their numbers: overflow, underflow, signed zero,
// non-finite spellings, integers beyond 64 bits, other notations and non-numbers.
constexpr const char* kExtremeValues[] = {
    "1e308", "-1e308", "1e309", "-1e309", "1e-320", "-0", "-0.0", "0", "nan", "-nan", "NaN",
    "inf", "-inf", "+inf", "Infinity", "1e99999", "-1e-99999", "9223372036854775807",
    "-9223372036854775808", "18446744073709551616", "0x1p3", "1_000", "1,5", "\"3\"", "true",
    "", "-", "1e", ".", "[]", "{}", "null"};
constexpr std::string_view kSeparators = ",;\t=: ";

struct Span {
  size_t begin, end;
};

std::vector<Span> Matches(const std::string& text, const std::regex& pattern) {
  std::vector<Span> spans;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), pattern); it != std::sregex_iterator();
       ++it)
    spans.push_back({static_cast<size_t>(it->position()),
                     static_cast<size_t>(it->position() + it->length())});
  return spans;
}

std::vector<Span> Lines(const std::string& text) {
  std::vector<Span> lines;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    end = end == std::string::npos ? text.size() : end + 1;
    lines.push_back({begin, end});
    begin = end;
  }
  return lines;
}

size_t LineOf(const std::string& text, size_t offset) {
  size_t line = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

class Mutator {
 public:
  explicit Mutator(uint64_t seed) : rng_(seed) {}

  size_t Below(size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }

  // Applies one mutation to `text`; returns what it did.
  std::string Apply(std::string& text) {
    if (text.empty()) {
      text = "x";
      return "empty text -> 'x'";
    }
    switch (Below(7)) {
      case 0: return FlipByte(text);
      case 1: return DeleteLine(text);
      case 2: return DuplicateLine(text);
      case 3:
      case 4: return ReplaceNumber(text);  // the most telling mutation: twice as likely
      case 5: return Truncate(text);
      default: return Below(2) ? RenameKey(text) : ChangeSeparator(text);
    }
  }

 private:
  std::string FlipByte(std::string& text) {
    const size_t at = Below(text.size());
    static constexpr char kSpecial[] = {'\0', '\n', '"', '\'', '[', ']', '{', '}', '=', ',', '#', '\\'};
    const char old = text[at];
    if (Below(2))
      text[at] = static_cast<char>(old ^ (1 << Below(8)));
    else
      text[at] = kSpecial[Below(sizeof kSpecial)];
    return "line " + std::to_string(LineOf(text, at)) + ": byte " + std::to_string(at) + " changed";
  }

  std::string DeleteLine(std::string& text) {
    const std::vector<Span> lines = Lines(text);
    const size_t l = Below(lines.size());
    text.erase(lines[l].begin, lines[l].end - lines[l].begin);
    return "line " + std::to_string(l + 1) + " deleted";
  }

  std::string DuplicateLine(std::string& text) {
    const std::vector<Span> lines = Lines(text);
    const size_t l = Below(lines.size());
    std::string line = text.substr(lines[l].begin, lines[l].end - lines[l].begin);
    if (line.empty() || line.back() != '\n') line += '\n';
    text.insert(lines[l].begin, line);
    return "line " + std::to_string(l + 1) + " duplicated";
  }

  std::string ReplaceNumber(std::string& text) {
    static const std::regex kNumber(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
    const std::vector<Span> numbers = Matches(text, kNumber);
    if (numbers.empty()) return FlipByte(text);
    const Span s = numbers[Below(numbers.size())];
    const std::string value = kExtremeValues[Below(std::size(kExtremeValues))];
    const std::string old = text.substr(s.begin, s.end - s.begin);
    text.replace(s.begin, s.end - s.begin, value);
    return "line " + std::to_string(LineOf(text, s.begin)) + ": number '" + old + "' -> '" + value + "'";
  }

  std::string Truncate(std::string& text) {
    const size_t at = Below(text.size());
    text.resize(at);
    return "truncated to " + std::to_string(at) + " bytes";
  }

  // A key, header cell or JSON member name: misspelt, re-cased, or swapped for another one.
  std::string RenameKey(std::string& text) {
    static const std::regex kName(R"([A-Za-z_][A-Za-z0-9_]*)");
    const std::vector<Span> names = Matches(text, kName);
    if (names.empty()) return FlipByte(text);
    const Span s = names[Below(names.size())];
    const std::string old = text.substr(s.begin, s.end - s.begin);
    std::string renamed;
    switch (Below(4)) {
      case 0: renamed = old + "_"; break;
      case 1: renamed = old.substr(0, old.size() - 1); break;
      case 2:
        renamed = old;
        for (char& c : renamed) c = static_cast<char>(std::islower(static_cast<unsigned char>(c)) ? std::toupper(c) : std::tolower(c));
        break;
      default: {
        const Span other = names[Below(names.size())];
        renamed = text.substr(other.begin, other.end - other.begin);
      }
    }
    text.replace(s.begin, s.end - s.begin, renamed);
    return "line " + std::to_string(LineOf(text, s.begin)) + ": name '" + old + "' -> '" + renamed + "'";
  }

  // A separator found in one line (or the whole file) replaced there by another one.
  std::string ChangeSeparator(std::string& text) {
    const std::vector<Span> lines = Lines(text);
    const bool whole = Below(2);
    const size_t l = Below(lines.size());
    const size_t begin = whole ? 0 : lines[l].begin, end = whole ? text.size() : lines[l].end;
    std::string present;
    for (char c : kSeparators)
      if (text.find(c, begin) < end) present += c;
    if (present.empty()) return FlipByte(text);
    const char from = present[Below(present.size())];
    char to = from;
    while (to == from) to = kSeparators[Below(kSeparators.size())];
    size_t changed = 0;
    for (size_t i = begin; i < end; ++i)
      if (text[i] == from) text[i] = to, ++changed;
    auto show = [](char c) { return c == '\t' ? std::string("tab") : std::string(1, c); };
    return (whole ? std::string("every") : "line " + std::to_string(l + 1) + ":") + " '" + show(from) +
           "' -> '" + show(to) + "' (" + std::to_string(changed) + ")";
  }

  std::mt19937_64 rng_;
};

std::optional<long long> EnvInteger(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return std::nullopt;
  return std::strtoll(v, nullptr, 10);
}

}  // namespace

Mutation Mutate(const std::string& text, uint64_t seed) {
  Mutator m(seed);
  Mutation result{text, ""};
  const size_t count = 1 + m.Below(3);
  for (size_t k = 0; k < count; ++k)
    result.description += (k ? "; " : "") + m.Apply(result.text);
  return result;
}

int MutationCount(int fallback) {
  return static_cast<int>(EnvInteger("MAGLEV_FUZZ_MUTATIONS").value_or(fallback));
}

uint64_t FirstSeed(uint64_t fallback) {
  return static_cast<uint64_t>(EnvInteger("MAGLEV_FUZZ_SEED").value_or(static_cast<long long>(fallback)));
}

}  // namespace maglev::fuzz
