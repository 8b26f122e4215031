maglev_add_test(test_tuned_lc
  model_test.cc characteristic_test.cc simulation_test.cc design_test.cc loop_margins_test.cc cli_test.cc
  identified_sets_test.cc carrier_interpolant_test.cc true_characteristic_test.cc
  LIBS maglev::design)
