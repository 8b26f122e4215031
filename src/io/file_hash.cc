#include "io/file_hash.h"

#include <cstdint>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace maglev {

std::optional<std::string> HashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    for (std::streamsize k = 0; k < in.gcount(); ++k) {
      h ^= static_cast<uint8_t>(buf[k]);
      h *= 1099511628211ull;  // FNV 64-bit prime
    }
    if (!in) break;
  }
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0') << h;
  return os.str();
}

}  // namespace maglev
