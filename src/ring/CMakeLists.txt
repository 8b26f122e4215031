target_sources(maglev_core PRIVATE
  mutual_inductance.cc ring_model.cc ring_jacobian.cc ring_simulation.cc ring_equilibrium.cc
  ring_sensitivity.cc ring_rig.cc)
