# Tuned-LC suspension (Jin & Higuchi 1996): model file, static state, closed-loop polynomial,
# envelope state-space model, nonlinear simulation. Sources join maglev_core.
target_sources(maglev_core PRIVATE
  model_file.cc static_state.cc polynomial.cc characteristic.cc true_characteristic.cc envelope_model.cc
  simulation.cc lc_rig.cc
  carrier_interpolant.cc)
