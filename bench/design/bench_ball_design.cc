// Times the ball levitator's gain design with the default goals (design/ball_gain_design.h) on
// the bundled Quanser model, and one margins computation of the designed loop (BallMargins);
// prints one JSON line with the times (best of 5 designs, best of 200 margin computations), the
// design, its margins and the discretised plant, for the SciPy peer (scipy_ball_margins.py).
#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>

#include "design/ball_gain_design.h"
#include "design/ball_loop.h"

namespace {

std::vector<std::vector<double>> Rows(const Eigen::MatrixXd& M) {
  std::vector<std::vector<double>> out(static_cast<size_t>(M.rows()));
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) out[static_cast<size_t>(i)].push_back(M(i, j));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace maglev;
  if (argc != 2) {
    std::cerr << "usage: bench_ball_design MODEL.toml\n";
    return 2;
  }
  const BallModel model = LoadBallModel(argv[1]);
  design::BallDesignOptions options;
  options.bounds = design::DefaultBallBounds(model);
  double best = 1e9;
  BallDesignResult r;
  for (int repeat = 0; repeat < 5; ++repeat) {
    const auto t0 = std::chrono::steady_clock::now();
    r = design::DesignBallGains(model, {model.values}, options);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const BallController c = design::WithGains(model.controller, r.gains);
  const design::BallPlantAt plant = design::PrepareBallPlant(model, model.values, c, model.experiment.r0);
  double margins_best = 1e9;
  LoopMargins m;
  for (int repeat = 0; repeat < 200; ++repeat) {
    const auto t0 = std::chrono::steady_clock::now();
    m = design::BallMargins(plant, c, true, false);
    margins_best = std::min(margins_best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  nlohmann::json j;
  j["tool"] = "maglev";
  j["seconds"] = best;
  j["margins_seconds"] = margins_best;
  j["feasible"] = r.feasible;
  j["evaluations"] = r.evaluations;
  j["worst_spectral_radius"] = r.worst_radius;
  j["gains"] = {{"Kp", r.gains.Kp}, {"Ki", r.gains.Ki}, {"Kd", r.gains.Kd}, {"Tf", r.gains.Tf}, {"Tr", r.gains.Tr}};
  j["margins"] = {{"gain_margin_up_db", m.gain_margin_up_db}, {"gain_margin_down_db", m.gain_margin_down_db},
                  {"phase_margin_deg", m.phase_margin_deg}, {"crossover_rad_s", m.crossover_rad_s},
                  {"delay_margin_s", m.delay_margin_s}, {"Ms", m.Ms}, {"noise_peak", m.noise_peak}};
  j["loop"] = {{"Phi", Rows(plant.plant.Phi)}, {"Gamma", std::vector<double>(plant.plant.Gamma.data(), plant.plant.Gamma.data() + plant.plant.Gamma.size())},
               {"PhiRead", Rows(plant.plant.PhiRead)},
               {"GammaRead", std::vector<double>(plant.plant.GammaRead.data(), plant.plant.GammaRead.data() + plant.plant.GammaRead.size())},
               {"C", std::vector<double>(plant.plant.lin.C.data(), plant.plant.lin.C.data() + plant.plant.lin.C.size())},
               {"Ts", c.Ts}, {"Kp", c.Kp}, {"Ki", c.Ki}, {"Kd", c.Kd}, {"Tf", c.Tf},
               {"calibration_gain", c.calibration_gain}, {"delay_samples", c.delay_samples}};
  std::cout << j.dump() << "\n";
  return 0;
}
