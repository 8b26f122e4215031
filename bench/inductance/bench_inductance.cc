// Benchmark: a 301-point M(z) curve, z = 0 ... 0.3 m, air + core, for the dataset
// geometry at the target accuracy (rel_tol 1e-9 per point), and the air part alone (for the
// side-by-side with air_scipy.py). Best of 3 runs, in-process, each run from scratch (the
// spectrum table is rebuilt every time).
//
// usage: inductance_bench GEOMETRY.toml AIR_OUT.txt
// prints: maglev_seconds, maglev_air_seconds, maglev_max_rel_error; writes "z M_air" lines.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "inductance/geometry.h"
#include "inductance/geometry_curve.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: inductance_bench GEOMETRY.toml AIR_OUT.txt\n";
    return 2;
  }
  const maglev::CoilRingGeometry geometry = maglev::LoadGeometry(argv[1]);
  maglev::CoilRingGeometry air_only = geometry;
  air_only.core.reset();
  std::vector<double> z;
  for (int i = 0; i <= 300; ++i) z.push_back(0.001 * i);
  maglev::GeometryCurveOptions options;
  options.rel_tol = 1e-9;

  auto best_of_3 = [&](const maglev::CoilRingGeometry& g, maglev::GeometryCurve* out) {
    double best = 1e300;
    for (int run = 0; run < 3; ++run) {
      const auto t0 = std::chrono::steady_clock::now();
      *out = maglev::ComputeGeometryCurve(g, z, options);
      const auto t1 = std::chrono::steady_clock::now();
      best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    }
    return best;
  };
  maglev::GeometryCurve full, air;
  const double t_full = best_of_3(geometry, &full);
  const double t_air = best_of_3(air_only, &air);
  std::printf("maglev_seconds %.6f\nmaglev_air_seconds %.6f\nmaglev_max_rel_error %.3e\n", t_full,
              t_air, std::max(full.max_rel_error, air.max_rel_error));
  std::ofstream os(argv[2]);
  os.precision(17);
  for (size_t i = 0; i < z.size(); ++i) os << z[i] << " " << air.M_air[i] << "\n";
  return full.converged && air.converged ? 0 : 1;
}
