// Times the full tuned-LC gain design (global + local, both signs, K_p in [0, 20],
// T in [1e-4, 1] s, n in [2, 20]) on Table I of Jin & Higuchi (1996), the margins of each sign's
// design computed as part of it (design/lc_loop.h). Prints one JSON line.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "design/gain_design.h"
#include "design/lc_loop.h"
#include "tuned_lc/model.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: bench_design MODEL.toml\n";
    return 2;
  }
  const maglev::TunedLcModel model = maglev::LoadTunedLcModel(argv[1]);
  maglev::design::GainDesignOptions options;  // default bounds (TunedLcDesignBounds in src/tuned_lc/model.h)
  options.signs = {-1, 1};
  options.seed = 1;
  double best_seconds = 1e9;
  maglev::design::GainDesignResult result;
  for (int repeat = 0; repeat < 5; ++repeat) {  // best of 5 against scheduling noise
    const auto t0 = std::chrono::steady_clock::now();
    result = maglev::design::DesignGains({model.nominal}, options);
    best_seconds = std::min(
        best_seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  // One margins computation of the chosen sign's design, as DesignGains does per sign and set.
  const maglev::SignDesign& chosen = result.by_sign[result.best];
  const maglev::TunedLcTrueSplit split = maglev::SplitTrueCharacteristic(model.nominal, chosen.gains.sign);
  double margins_seconds = 1e9;
  for (int repeat = 0; repeat < 200; ++repeat) {
    const auto t0 = std::chrono::steady_clock::now();
    const maglev::LoopMargins m = maglev::design::TunedLcMargins(split, chosen.gains, true);
    margins_seconds = std::min(
        margins_seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (!m.problem.empty()) return 3;
  }
  nlohmann::json j;
  j["tool"] = "maglev";
  j["seconds"] = best_seconds;
  j["margins_seconds"] = margins_seconds;
  for (const auto& d : result.by_sign) {
    j["by_sign"][std::to_string(d.sign)] = {{"spectral_abscissa", d.spectral_abscissa},
                                            {"Kp", d.gains.Kp}, {"T", d.gains.T}, {"n", d.gains.n},
                                            {"evaluations", d.evaluations},
                                            {"Ms", d.margins.problem.empty() ? nlohmann::json(d.margins.Ms) : nlohmann::json(nullptr)}};
  }
  std::cout << j.dump() << "\n";
  return 0;
}
