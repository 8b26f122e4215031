// Built against an installed maglev with find_package(maglev): the filament mutual inductance
// of two coaxial circles of radii 0.2 m and 0.25 m, checked against the values published in
// the NASA Ames space-settlement design study, Appendix A (/work/shared/reference-values.md):
// 2.4877e-7 H at 0.1 m and 1.23945e-7 H at 0.2 m, printed to about 1e-4 relative.
// Also parses a bounds list through maglev::identify, so the Ceres-linked library links too.
#include <cmath>
#include <cstdio>
#include <utility>

#include <maglev/common/command_line.h>
#include <maglev/identify/identify_request.h>
#include <maglev/inductance/filament.h>

int main() {
  struct Case {
    double d, published;
  };
  const Case cases[] = {{0.1, 2.4877e-7}, {0.2, 1.23945e-7}};
  int failures = 0;
  for (const Case& c : cases) {
    const double M = maglev::FilamentMutualInductance(0.2, 0.25, c.d);
    const double rel = std::fabs(M - c.published) / c.published;
    std::printf("M(d = %s m) = %s H (published %g H, relative difference %.1e)\n", maglev::Exact(c.d).c_str(),
                maglev::Exact(M).c_str(), c.published, rel);
    if (!(rel < 2e-4)) ++failures;
  }
  const maglev::identify::BoundsMap bounds = maglev::identify::ParseBounds("R1=5:20");
  if (bounds.at("R1") != std::make_pair(5.0, 20.0)) ++failures;
  std::printf("%s\n", failures ? "FAILED" : "consumer: OK");
  return failures ? 1 : 0;
}
