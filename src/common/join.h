// "R1, l1, beta": names joined for messages.
#pragma once

#include <string>
#include <vector>

namespace maglev {

inline std::string Join(const std::vector<std::string>& names, const char* separator = ", ") {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : separator) + n;
  return s;
}

}  // namespace maglev
