// M(z) and dM/dz of a coil and ring (eq 8: M = M_air + M_core, eqs 9 and 11) on a grid of
// gaps z, for `maglev inductance` and the `geometry` M(z) model.
#pragma once

#include <string>
#include <vector>

#include "inductance/geometry.h"

namespace maglev {

struct GeometryCurveOptions {
  // Target for each z: estimated |error| of M <= rel_tol * |M| and of dM/dz <= rel_tol *
  // max(|dM/dz|, |M| / max_length) (the floor makes a zero slope, e.g. at a symmetric
  // nested position, attainable).
  double rel_tol = 1e-9;
  // Gauss–Kronrod panels allowed per z before giving up (the result is kept, the summary
  // reports the tolerance as missed).
  int max_panels = 20000;
  bool progress = false;  // progress bar on stderr (only when stderr is a terminal)
};

struct GeometryCurve {
  std::vector<double> z;            // m
  std::vector<double> M;            // M_air + M_core, H
  std::vector<double> dM_dz;        // H/m
  std::vector<double> M_air;        // eq 9, H
  std::vector<double> M_core;       // Re of eq 11 (the inductive part), H
  std::vector<double> M_core_imag;  // Im of eq 11 for a conducting core (e^{j omega t}
                                    // convention; mutual resistance = -omega * M_core_imag), H
  std::vector<double> dM_air_dz;    // H/m
  std::vector<double> dM_core_dz;   // H/m
  std::vector<double> rel_error;    // estimated relative error of (M, dM/dz), max of the two

  // Pessimistic defaults: a curve nobody computed has not converged.
  bool converged = false;
  double max_rel_error = 1.0;
  std::string message = "ComputeGeometryCurve was not called.";
  int spectrum_evaluations = 0;  // spectrum samples for the table (the expensive part)
  int integrand_evaluations = 0;  // table lookups over all z
  bool lossy_core = false;

  std::string BriefReport() const;
};

// Throws InputError if the geometry is invalid or the cross-sections intersect at some z
// (the message names the z). Never returns a curve with non-finite values.
GeometryCurve ComputeGeometryCurve(const CoilRingGeometry& geometry, const std::vector<double>& z,
                                   const GeometryCurveOptions& options = {});

}  // namespace maglev
