maglev_add_test(test_identify curve_fits_test.cc curve_fits_calibration_test.cc curve_fits_cli_test.cc goodness_of_fit_test.cc start_agreement_test.cc
  ring_identification_test.cc identify_cli_test.cc measurement_noise_test.cc lc_identification_test.cc experiment_plan_test.cc lc_experiment_plan_test.cc model_sensors_cli_test.cc LIBS maglev::identify)
add_dependencies(test_identify maglev)
target_sources(test_identify PRIVATE directions_test.cc)
# Seeded Monte-Carlo calibration of the trace identification (with the RL test rig).
maglev_add_test(test_calibration calibration_test.cc ../rig/rl_spring_rig.cc LIBS maglev::identify)
# The experiment search of maglev plan --search against a hand-made grid.
maglev_add_test(test_experiment_search experiment_search_test.cc LIBS maglev::design maglev::identify)
