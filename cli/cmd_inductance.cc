// maglev inductance: M(z) and dM/dz of a coil and ring (optionally on an iron core) from
// their geometry (eqs 8, 9, 11 of seed 000, eq 11 rederived; see docs/mutual_inductance.md).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <sstream>

#include "common/command_line.h"
#include "cli/commands.h"
#include "cli/validators.h"
#include "cli/output_paths.h"
#include "inductance/geometry.h"
#include "inductance/geometry_curve.h"
#include "inductance/z_grid.h"
#include "io/csv.h"

namespace maglev::cli {
namespace {

struct InductanceOptions {
  std::string geometry;
  std::string z;
  std::string out;
  double rel_tol = 1e-9;
};

void RunInductance(const InductanceOptions& o) {
  CheckOutputPaths({o.geometry}, {{"--out", o.out}});
  const std::vector<double> z = ParseZGrid(o.z);
  const CoilRingGeometry geometry = LoadGeometry(o.geometry);
  GeometryCurveOptions options;
  options.rel_tol = o.rel_tol;
  options.progress = true;
  const GeometryCurve curve = ComputeGeometryCurve(geometry, z, options);

  std::vector<std::string> header = {"z", "M", "dM_dz", "M_air", "M_core"};
  std::vector<std::vector<double>> columns = {curve.z, curve.M, curve.dM_dz, curve.M_air, curve.M_core};
  if (curve.lossy_core) {
    header.push_back("M_core_imag");
    columns.push_back(curve.M_core_imag);
  }
  std::ostringstream err;
  err.precision(3);
  err << "max estimated relative error " << curve.max_rel_error << " (target " << o.rel_tol << ")";
  std::vector<std::string> comments = {
      "maglev inductance --geometry " + o.geometry + " --z " + o.z + " --rel-tol " + Exact(o.rel_tol),
      "units: z m, M H, dM_dz H/m; M = M_air + M_core (eq 8), M_core = Re of eq 11",
      err.str()};
  if (curve.lossy_core) {
    comments.push_back("conducting core: M_core_imag = Im of eq 11 (e^{j omega t}); mutual "
                       "resistance = -omega * M_core_imag");
  }
  if (!o.out.empty()) WriteCsv(o.out, header, columns, comments);
  std::cout << curve.BriefReport() << "\n";
  if (z.size() == 1) {
    std::cout.precision(12);
    std::cout << "z = " << z[0] << " m: M = " << curve.M[0] << " H (air " << curve.M_air[0]
              << ", core " << curve.M_core[0] << "), dM/dz = " << curve.dM_dz[0] << " H/m\n";
  }
  if (!o.out.empty()) std::cout << "curve written to " << o.out << "\n";
}

}  // namespace

void RegisterInductance(CLI::App& app) {
  auto o = std::make_shared<InductanceOptions>();
  CLI::App* cmd = app.add_subcommand(
      "inductance",
      "Mutual inductance M(z) between the coil and the ring from their geometry (eqs 8, 9,\n"
      "11): air part over both rectangular cross-sections plus the part due to an infinitely\n"
      "long coaxial core. The geometry file (TOML, lengths in m) has [coil] a, h_a, w_a, N_a;\n"
      "[ring] b, h_b, w_b, N_b (default 1); optional [core] R (m), mu_r, sigma (S/m, default 0\n"
      "= laminated), f (Hz, needed when sigma > 0). z (m) is the gap between the coil's top\n"
      "face and the ring's bottom face. Writes CSV columns z (m), M (H), dM_dz (H/m),\n"
      "M_air (H), M_core (H) [, M_core_imag (H) for a conducting core].");
  cmd->add_option("--geometry", o->geometry, "Geometry file (TOML)")->required();
  cmd->add_option("--z", o->z, "Gaps, m: START:STOP:STEP (inclusive) or a single VALUE")->required();
  cmd->add_option("--out", o->out, "Output CSV file (written atomically); omit to print only");
  cmd->add_option("--rel-tol", o->rel_tol,
                  "Target relative error of M and dM/dz at each z (default 1e-9)")
      ->check(Within(1e-14, 1e-2));
  cmd->callback([o] { RunInductance(*o); });
}

}  // namespace maglev::cli
