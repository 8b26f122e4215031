// Preconditions of the special functions. Their arguments come from validated geometry, so a
// violation is a bug in the caller: std::logic_error (exit status 3), kept in Release builds.
#pragma once

#include <stdexcept>

namespace maglev::special {

inline void Require(bool ok, const char* what) {
  if (!ok) throw std::logic_error(what);
}

}  // namespace maglev::special
