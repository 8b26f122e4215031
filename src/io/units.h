// Units written in CSV headers (`t [ms]`, `i1 (mA)`, `zdot [mm/s]`): a prefixed SI unit, or a
// quotient of two, converted to SI.
#pragma once

#include <optional>
#include <string>

namespace maglev {

struct UnitScale {
  double factor = 1.0;  // SI value = factor × written value
  std::string si;       // the SI unit: "s", "m", "A", "m/s", ...
};

// Prefixes p n u µ m c k M on the units s, m, A, V, Hz, H, F, N, Ohm (or Ω) and g (→ kg), and
// quotients of two of them ("mm/s", "N/m"). nullopt for anything else.
std::optional<UnitScale> ParseUnit(const std::string& unit);

// For messages: what ParseUnit accepts.
const char* KnownUnits();

}  // namespace maglev
