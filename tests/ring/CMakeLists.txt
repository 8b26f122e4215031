maglev_add_test(test_ring mutual_inductance_test.cc ring_simulation_test.cc ring_equilibrium_test.cc
  ring_sensitivity_test.cc dop853_test.cc)
