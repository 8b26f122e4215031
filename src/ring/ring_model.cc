#include "ring/ring_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/errors.h"
#include "inductance/geometry.h"
#include "inductance/geometry_curve.h"
#include "io/csv.h"
#include "io/model_sensors.h"
#include "io/model_system.h"
#include "io/toml_reader.h"

namespace maglev {

double Supply::Voltage(double t) const {
  if (measured) return measured->Evaluate(t);
  return std::sqrt(2.0) * V_rms * std::cos(omega() * t + phase);
}

namespace {

std::shared_ptr<const MzCurve> LoadTableCurve(const std::string& path) {
  CsvTable table = ReadCsv(path);
  const size_t zc = table.Require("z"), mc = table.Require("M");
  table.RequireStrictlyIncreasing(zc);
  if (table.rows() < 2) throw InputError(path + ": an M(z) table needs at least 2 rows");
  for (size_t r = 0; r < table.rows(); ++r) {
    if (!table.present[mc][r] || !(table.columns[mc][r] > 0.0))
      throw InputError(path + ":" + std::to_string(table.lines[r]) +
                       ": column 'M' must be given and > 0");
  }
  return std::make_shared<const MzCurve>(MzCurve::Monotone(table.columns[zc], table.columns[mc]));
}

// model = "geometry": M(z) from eqs 9 + 11 (src/inductance) on z = 0 ... 0.5 m in 1 mm steps
// at 1e-9 relative, cached as a cubic Hermite curve with the exact slopes (interpolation
// error ~ h^4 M''''/384 < 1e-9 relative for decay rates below ~25 /m).
std::shared_ptr<const MzCurve> LoadGeometryCurve(const std::string& path) {
  std::vector<double> z;
  for (int i = 0; i <= 500; ++i) z.push_back(1e-3 * i);
  const GeometryCurve c = ComputeGeometryCurve(LoadGeometry(path), z);
  return std::make_shared<const MzCurve>(MzCurve::Hermite(c.z, c.M, c.dM_dz));
}

MzModel ReadMutualInductance(TomlSection& s, RingParameters<double>& p) {
  MzModel mz;
  const std::string kind = s.String("model");
  if (kind == "exponential") {
    mz.kind = MzKind::kExponential;
    p[kMz0] = s.InRange("alpha1", 1e-12, 10.0, "H");
    p[kMz1] = s.InRange("alpha2", 0.0, 10.0, "H");
    p[kMz2] = s.InRange("beta1", 1e-3, 1e5, "1/m");
    p[kMz3] = s.InRange("beta2", 1e-3, 1e5, "1/m");
  } else if (kind == "semi_empirical") {
    mz.kind = MzKind::kSemiEmpirical;
    p[kMz0] = s.InRange("gamma", 1e-3, 1e9, "V/m");
    p[kMz1] = s.InRange("delta", 1e-6, 1e7, "V");
  } else if (kind == "table") {
    mz.kind = MzKind::kTable;
    const std::string file = s.ResolvePath(s.String("curve"));
    try {
      mz.curve = LoadTableCurve(file);
    } catch (const InputError& e) {
      s.Fail("curve", e.what());
    }
    mz.source = file;
  } else if (kind == "geometry") {
    mz.kind = MzKind::kGeometry;
    const std::string file = s.ResolvePath(s.String("geometry"));
    try {
      mz.curve = LoadGeometryCurve(file);
    } catch (const InputError& e) {
      s.Fail("geometry", e.what());
    }
    mz.source = file;
  } else {
    s.Fail("model", "must be exponential, semi_empirical, table or geometry (got \"" + kind + "\")");
  }
  return mz;
}

}  // namespace

RingModel LoadRingModel(const std::string& path) {
  TomlSection root = ParseModelFile(path, "thomson_ring");
  RingModel model;
  model.file = path;
  RingParameters<double>& p = model.parameters;
  {
    TomlSection c = root.Section("circuit");
    p[kR1] = c.InRange("R1", 1e-6, 1e6, "Ohm");
    p[kL1] = c.InRange("l1", 1e-12, 1e3, "H");
    p[kR2] = c.InRange("R2", 1e-12, 1e3, "Ohm");
    p[kL2] = c.InRange("l2", 1e-12, 1e3, "H");
    c.Finish();
  }
  {
    TomlSection m = root.Section("mechanics");
    p[kMass] = m.InRange("m", 1e-6, 1e3, "kg");
    p[kBeta] = m.InRange("beta", 0.0, 1e6, "N s/m");
    p[kGravity] = m.OptionalInRange("g", 1e-3, 1e3, "m/s^2").value_or(9.81);
    m.Finish();
  }
  {
    TomlSection s = root.Section("supply");
    model.supply.V_rms = s.InRange("V_rms", 0.0, 1e5, "V");
    model.supply.f = s.InRange("f", 1e-3, 1e6, "Hz");
    model.supply.phase = s.OptionalInRange("phase", -1e3, 1e3, "rad").value_or(0.0);
    s.Finish();
  }
  {
    TomlSection s = root.Section("mutual_inductance");
    model.mutual_inductance = ReadMutualInductance(s, p);
    s.Finish();
  }
  AcceptSensorsTable(root);  // [sensors]: io/model_sensors.h
  root.Finish();
  if (const std::string why = CheckRingModel(model); !why.empty())
    throw InputError(path + ": " + why);
  return model;
}

std::string CheckRingModel(const RingModel& model) {
  const RingParameters<double>& p = model.parameters;
  std::ostringstream os;
  for (auto [slot, name] : {std::pair{kR1, "R1"}, {kL1, "l1"}, {kR2, "R2"}, {kL2, "l2"},
                            {kMass, "m"}, {kGravity, "g"}}) {
    if (!(p[slot] > 0.0)) return std::string("key '") + name + "' must be > 0";
  }
  if (!(p[kBeta] >= 0.0)) return "key 'mechanics.beta' must be >= 0";
  const MzModel& mz = model.mutual_inductance;
  if (mz.kind == MzKind::kExponential) {
    if (!(p[kMz0] > 0.0) || !(p[kMz1] >= 0.0) || !(p[kMz2] > 0.0) || !(p[kMz3] > 0.0))
      return "M(z) parameters alpha1, beta1, beta2 must be > 0 and alpha2 >= 0";
  } else if (mz.kind == MzKind::kSemiEmpirical) {
    if (!(p[kMz0] > 0.0) || !(p[kMz1] > 0.0)) return "M(z) parameters gamma, delta must be > 0";
  }
  // M(z) is largest at the lowest height it is defined at (the ring resting on the coil).
  const double z_low = std::max(0.0, mz.z_min());
  const double m_max = mz.curve ? mz.curve->MaxM() : EvaluateMz(mz, p, model.omega(), z_low).M;
  if (!(p[kL1] * p[kL2] > m_max * m_max)) {
    os << "non-physical inductances: l1*l2 = " << p[kL1] * p[kL2]
       << " H^2 must exceed max M(z)^2 = " << m_max * m_max
       << " H^2 (the inductance matrix must be positive definite)";
    return os.str();
  }
  return "";
}

std::vector<ParameterInfo> RingParameterInfo(MzKind kind) {
  std::vector<ParameterInfo> info = {
      {kR1, "R1", "Ohm"}, {kL1, "l1", "H"},      {kR2, "R2", "Ohm"},
      {kL2, "l2", "H"},   {kMass, "m", "kg"},    {kBeta, "beta", "N s/m"},
  };
  if (kind == MzKind::kExponential) {
    info.push_back({kMz0, "alpha1", "H"});
    info.push_back({kMz1, "alpha2", "H"});
    info.push_back({kMz2, "beta1", "1/m"});
    info.push_back({kMz3, "beta2", "1/m"});
  } else if (kind == MzKind::kSemiEmpirical) {
    info.push_back({kMz0, "gamma", "V/m"});
    info.push_back({kMz1, "delta", "V"});
  }
  return info;
}

std::string FormatRingModel(const RingModel& model, const std::vector<std::string>& header) {
  const RingParameters<double>& p = model.parameters;
  std::ostringstream os;
  os.precision(17);
  for (const auto& line : header) os << "# " << line << "\n";
  os << "system = \"thomson_ring\"\n\n";
  os << "[circuit]\nR1 = " << p[kR1] << "  # coil resistance, Ohm\nl1 = " << p[kL1]
     << "  # coil inductance, H\nR2 = " << p[kR2] << "  # ring resistance, Ohm\nl2 = " << p[kL2]
     << "  # ring inductance, H\n\n";
  os << "[mechanics]\nm = " << p[kMass] << "  # ring mass, kg\nbeta = " << p[kBeta]
     << "  # friction, N s/m\ng = " << p[kGravity] << "  # m/s^2\n\n";
  os << "[supply]\nV_rms = " << model.supply.V_rms << "  # V\nf = " << model.supply.f
     << "  # Hz\n";
  if (model.supply.phase != 0.0) os << "phase = " << model.supply.phase << "  # rad\n";
  os << "\n[mutual_inductance]\nmodel = \"" << MzKindName(model.mutual_inductance.kind) << "\"\n";
  switch (model.mutual_inductance.kind) {
    case MzKind::kExponential:
      os << "alpha1 = " << p[kMz0] << "  # H\nalpha2 = " << p[kMz1] << "  # H\nbeta1 = "
         << p[kMz2] << "  # 1/m\nbeta2 = " << p[kMz3] << "  # 1/m\n";
      break;
    case MzKind::kSemiEmpirical:
      os << "gamma = " << p[kMz0] << "  # V/m\ndelta = " << p[kMz1] << "  # V\n";
      break;
    case MzKind::kTable:
    case MzKind::kGeometry:
      os << (model.mutual_inductance.kind == MzKind::kTable ? "curve" : "geometry") << " = \""
         << model.mutual_inductance.source << "\"\n";
      break;
  }
  return os.str();
}

}  // namespace maglev
