// Coil, ring and optional iron core of a Thomson-ring rig (symbols of seed 000, Fig. 3), and
// the geometry file that describes them. All lengths in m.
//
//   [coil] a, h_a, w_a, N_a     inner radius, radial thickness, axial width, turns
//   [ring] b, h_b, w_b, N_b     the same for the ring (N_b defaults to 1)
//   [core] R, mu_r, sigma, f    optional infinitely long coaxial cylinder: radius (m), relative
//                               permeability, conductivity (S/m, default 0 = laminated) and
//                               supply frequency (Hz, required when sigma > 0)
//
// Axial convention of eq 9: the coil occupies z' in [-w_a, 0], the ring [z, z + w_b]; z is the
// gap between the coil's top face and the ring's bottom face (negative = axial overlap).
#pragma once

#include <optional>
#include <string>

namespace maglev {

// A winding with a rectangular cross-section and uniform current density over it.
struct Winding {
  double r = 0.0;  // inner radius a (or b), m
  double h = 0.0;  // radial thickness h_a (h_b), m
  double w = 0.0;  // axial width w_a (w_b), m
  double N = 1.0;  // turns N_a (N_b)
  double r_outer() const { return r + h; }
};

struct Core {
  double R = 0.0;      // radius, m
  double mu_r = 1.0;   // relative permeability
  double sigma = 0.0;  // conductivity, S/m (0: laminated, eddy currents suppressed)
  double f = 0.0;      // supply frequency, Hz (used only when sigma > 0)
  bool lossy() const { return sigma > 0.0 && f > 0.0; }
};

struct CoilRingGeometry {
  Winding coil;
  Winding ring;
  std::optional<Core> core;
  std::string source;  // file it was read from, for messages ("" if built in code)
};

// Reads and validates a geometry file. Unknown keys, missing keys, non-positive sizes and a
// core that does not fit inside both bores are InputErrors naming the file, key and reason.
CoilRingGeometry LoadGeometry(const std::string& path);

// Throws InputError (prefixed by `where`) unless sizes are positive and finite, the turns
// positive, and the core (if any) has 0 < R < a, R < b, mu_r > 0, sigma >= 0, f >= 0.
void ValidateGeometry(const CoilRingGeometry& geometry, const std::string& where);

// True if the coil and ring cross-sections overlap in a region of positive area at gap z
// (touching along an edge or at a corner is allowed).
bool CrossSectionsIntersect(const CoilRingGeometry& geometry, double z);

}  // namespace maglev
