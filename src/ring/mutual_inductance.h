// Mutual-inductance models M(z) between the coil and the ring (z: gap between the coil's top
// face and the ring's bottom face, m). All give M, dM/dz and d²M/dz² from one interface.
//   exponential     eq 12:  M = α1 e^(−β1 z) + α2 e^(−β2 z)
//   semi_empirical  eq 52:  M = sqrt(2 m g |Z1|² |Z2|² / (ω² l2 γ (γ|z| + δ))),
//                           Z1 = R1 + jωl1, Z2 = R2 + jωl2  (from V_rms = γ z + δ, eq 50)
//   table           a curve z,M with monotone cubic (Fritsch–Carlson) interpolation
//   geometry        a curve z,M,dM/dz computed from coil/ring/core geometry (eqs 9, 11),
//                   cubic Hermite with the exact slopes
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "common/scalar.h"
#include "ring/ring_parameters.h"

namespace maglev {

// A tabulated M(z) as a piecewise cubic Hermite curve (C¹). Outside [z_min, z_max] it is not
// defined; callers check InRange().
class MzCurve {
 public:
  // Monotone cubic through (z, M) (Fritsch–Carlson slopes). z strictly increasing, >= 2 points.
  static MzCurve Monotone(std::vector<double> z, std::vector<double> m);
  // Cubic Hermite with given exact slopes dM/dz at the nodes.
  static MzCurve Hermite(std::vector<double> z, std::vector<double> m, std::vector<double> dm);

  double z_min() const { return z_.front(); }
  double z_max() const { return z_.back(); }
  bool InRange(double z) const { return z >= z_.front() && z <= z_.back(); }
  double MaxM() const;
  // M, dM/dz, d²M/dz² at z (clamped into range; check InRange first).
  void Evaluate(double z, double* m, double* dm, double* d2m) const;

  const std::vector<double>& nodes() const { return z_; }
  const std::vector<double>& values() const { return m_; }

 private:
  std::vector<double> z_, m_, dm_;
};

enum class MzKind { kExponential, kSemiEmpirical, kTable, kGeometry };

struct MzModel {
  MzKind kind = MzKind::kExponential;
  std::shared_ptr<const MzCurve> curve;  // table and geometry
  std::string source;                    // the curve's or geometry's file, for messages
  // z range in which the model is defined (curves), or [0, +inf).
  double z_min() const { return curve ? curve->z_min() : -INFINITY; }
  double z_max() const { return curve ? curve->z_max() : INFINITY; }
};

const char* MzKindName(MzKind kind);
// Names of the M(z) parameters used by `kind` (in slot order kMz0...), e.g. {"alpha1", ...}.
std::vector<std::string> MzParameterNames(MzKind kind);

template <typename T>
struct MzValue {
  T M;     // H
  T dM;    // dM/dz, H/m
};

// M(z) and dM/dz for parameters `p` at angular supply frequency `omega` (rad/s; used by the
// semi-empirical model, whose amplitude involves the circuit).
template <typename T>
MzValue<T> EvaluateMz(const MzModel& model, const RingParameters<T>& p, double omega,
                      const T& z) {
  using std::exp;
  using std::sqrt;
  switch (model.kind) {
    case MzKind::kExponential: {
      const T e1 = p[kMz0] * exp(-p[kMz2] * z);
      const T e2 = p[kMz1] * exp(-p[kMz3] * z);
      return {e1 + e2, -p[kMz2] * e1 - p[kMz3] * e2};
    }
    case MzKind::kSemiEmpirical: {
      const T& gamma = p[kMz0];
      const T& delta = p[kMz1];
      const T z1sq = p[kR1] * p[kR1] + omega * omega * p[kL1] * p[kL1];
      const T z2sq = p[kR2] * p[kR2] + omega * omega * p[kL2] * p[kL2];
      const double sign = ValueOf(z) < 0.0 ? -1.0 : 1.0;
      const T u = gamma * (sign * z) + delta;  // γ|z| + δ = V_rms(z), eq 50
      const T m = sqrt(2.0 * p[kMass] * p[kGravity] * z1sq * z2sq /
                       (omega * omega * p[kL2] * gamma * u));
      return {m, -0.5 * m * sign * gamma / u};
    }
    case MzKind::kTable:
    case MzKind::kGeometry: {
      double m = 0.0, dm = 0.0, d2m = 0.0;
      model.curve->Evaluate(ValueOf(z), &m, &dm, &d2m);
      return {Lift(m, dm, z), Lift(dm, d2m, z)};
    }
  }
  return {T(0.0), T(0.0)};
}

// d²M/dz² at z for the plain-double parameters (analytic for the closed forms).
double MzSecondDerivative(const MzModel& model, const RingParameters<double>& p, double omega,
                          double z);

}  // namespace maglev
