maglev_add_test(test_rig rl_spring_rig.cc rig_engine_test.cc directions_mc_test.cc profile_likelihood_test.cc
                integration_check_test.cc two_clocks_test.cc LIBS maglev::identify)
