maglev_add_test(test_ball_levitator
  model_test.cc identify_test.cc design_test.cc quantisation_test.cc loop_margins_test.cc
  LIBS maglev::design)
