#include "io/units.h"

#include <array>
#include <utility>

namespace maglev {
namespace {

// One prefixed unit: "ms" → (1e-3, "s"). The longest base that ends the text wins, so "m" is
// metres and "mm" millimetres, "min" is not a unit here.
std::optional<UnitScale> ParseSimple(const std::string& u) {
  static const std::array<std::pair<const char*, double>, 3> kSpecial = {{
      {"Ohm", 1.0}, {"\xCE\xA9", 1.0}, {"g", 1e-3}}};  // "Ω"; grams → kg
  static const std::array<const char*, 8> kBases = {"Hz", "s", "m", "A", "V", "H", "F", "N"};
  static const std::array<std::pair<const char*, double>, 9> kPrefixes = {{
      {"", 1.0}, {"p", 1e-12}, {"n", 1e-9}, {"u", 1e-6}, {"\xC2\xB5", 1e-6}, {"m", 1e-3},
      {"c", 1e-2}, {"k", 1e3}, {"M", 1e6}}};
  auto with_prefix = [&](const std::string& base, const std::string& si, double scale) -> std::optional<UnitScale> {
    if (u.size() < base.size() || u.compare(u.size() - base.size(), base.size(), base) != 0)
      return std::nullopt;
    const std::string prefix = u.substr(0, u.size() - base.size());
    for (const auto& [p, f] : kPrefixes)
      if (prefix == p) return UnitScale{f * scale, si};
    return std::nullopt;
  };
  for (const auto& [base, scale] : kSpecial)
    if (auto s = with_prefix(base, base == std::string("g") ? "kg" : "Ohm", scale)) return s;
  for (const char* base : kBases)
    if (auto s = with_prefix(base, base, 1.0)) return s;
  return std::nullopt;
}

}  // namespace

std::optional<UnitScale> ParseUnit(const std::string& unit) {
  const size_t slash = unit.find('/');
  if (slash == std::string::npos) return ParseSimple(unit);
  const auto num = ParseSimple(unit.substr(0, slash)), den = ParseSimple(unit.substr(slash + 1));
  if (!num || !den) return std::nullopt;
  return UnitScale{num->factor / den->factor, num->si + "/" + den->si};
}

const char* KnownUnits() {
  return "s, m, A, V, Hz, H, F, N, Ohm, g with a prefix p, n, u, µ, m, c, k or M, and quotients "
         "such as mm/s";
}

}  // namespace maglev
