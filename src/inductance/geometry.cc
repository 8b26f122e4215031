#include "inductance/geometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/errors.h"
#include "io/toml_reader.h"

namespace maglev {
namespace {

Winding ReadWinding(TomlSection section, const char* r, const char* h, const char* w,
                    const char* n, std::optional<double> default_turns) {
  Winding winding;
  // Lengths from a micrometre to 10 m: outside, the Bessel integrals of M(z) overflow or the
  // rig is not a table-top one.
  winding.r = section.InRange(r, 1e-6, 10.0, "m");
  winding.h = section.InRange(h, 1e-6, 10.0, "m");
  winding.w = section.InRange(w, 1e-6, 10.0, "m");
  auto turns = section.OptionalInRange(n, 1.0, 1e7, "turns");
  if (!turns && !default_turns) section.Fail(n, "missing (required)");
  winding.N = turns ? *turns : *default_turns;
  section.Finish();
  return winding;
}

std::string Number(double value) {
  std::ostringstream os;
  os.precision(10);
  os << value;
  return os.str();
}

}  // namespace

CoilRingGeometry LoadGeometry(const std::string& path) {
  TomlSection root = TomlSection::ParseFile(path);
  CoilRingGeometry geometry;
  geometry.source = path;
  geometry.coil = ReadWinding(root.Section("coil"), "a", "h_a", "w_a", "N_a", std::nullopt);
  geometry.ring = ReadWinding(root.Section("ring"), "b", "h_b", "w_b", "N_b", 1.0);
  if (auto section = root.OptionalSection("core")) {
    Core core;
    core.R = section->InRange("R", 1e-6, 10.0, "m");
    core.mu_r = section->InRange("mu_r", 1.0, 1e6, "");  // relative permeability (iron < 1e6)
    core.sigma = section->OptionalInRange("sigma", 0.0, 1e9, "S/m").value_or(0.0);
    const auto f = section->OptionalInRange("f", 0.0, 1e7, "Hz");
    if (core.sigma > 0.0 && !f) section->Fail("f", "required when sigma > 0 (eddy currents need the frequency)");
    core.f = f.value_or(0.0);
    if (core.R >= geometry.coil.r) {
      section->Fail("R", "core radius " + Number(core.R) + " m must be smaller than the coil bore a = " +
                             Number(geometry.coil.r) + " m");
    }
    if (core.R >= geometry.ring.r) {
      section->Fail("R", "core radius " + Number(core.R) + " m must be smaller than the ring bore b = " +
                             Number(geometry.ring.r) + " m");
    }
    section->Finish();
    geometry.core = core;
  }
  root.Finish();
  ValidateGeometry(geometry, path);
  return geometry;
}

void ValidateGeometry(const CoilRingGeometry& g, const std::string& where) {
  auto fail = [&](const std::string& what) { throw InputError(where + ": " + what); };
  auto positive = [&](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) fail(std::string(name) + " must be > 0 and finite (got " + Number(v) + ")");
  };
  positive(g.coil.r, "coil.a");
  positive(g.coil.h, "coil.h_a");
  positive(g.coil.w, "coil.w_a");
  positive(g.coil.N, "coil.N_a");
  positive(g.ring.r, "ring.b");
  positive(g.ring.h, "ring.h_b");
  positive(g.ring.w, "ring.w_b");
  positive(g.ring.N, "ring.N_b");
  if (g.core) {
    positive(g.core->R, "core.R");
    positive(g.core->mu_r, "core.mu_r");
    if (!(g.core->sigma >= 0.0) || !(g.core->f >= 0.0)) fail("core.sigma and core.f must be >= 0");
    if (g.core->R >= g.coil.r) fail("core.R must be smaller than the coil bore coil.a");
    if (g.core->R >= g.ring.r) fail("core.R must be smaller than the ring bore ring.b");
  }
}

bool CrossSectionsIntersect(const CoilRingGeometry& g, double z) {
  const double radial = std::min(g.coil.r_outer(), g.ring.r_outer()) - std::max(g.coil.r, g.ring.r);
  const double axial = std::min(0.0, z + g.ring.w) - std::max(-g.coil.w, z);
  return radial > 0.0 && axial > 0.0;
}

}  // namespace maglev
