// Finds a non-finite number written as text ("nan", "-inf", "Infinity", any case) in a command's
// output or a file it wrote: maglev writes a missing value as null (JSON) or an empty cell
// (CSV), never as a non-finite number.
#pragma once

#include <algorithm>
#include <regex>
#include <string>

namespace maglev::fuzz {

// The first such token with its line ("line 3: 'nan'"), or "" if there is none.
inline std::string NonFiniteToken(const std::string& text) {
  static const std::regex kToken(R"((^|[^A-Za-z0-9_])([-+]?(nan|inf|infinity))($|[^A-Za-z0-9_]))",
                                 std::regex::icase);
  std::smatch m;
  if (!std::regex_search(text, m, kToken)) return "";
  const auto at = m.position(2);
  const long line = 1 + std::count(text.begin(), text.begin() + at, '\n');
  return "line " + std::to_string(line) + ": '" + m.str(2) + "'";
}

}  // namespace maglev::fuzz
