maglev_add_test(test_cli cli_test.cc outputs_test.cc fault_catalogue_test.cc interruption_test.cc)
add_dependencies(test_cli maglev)
# A fleet end to end: batch plan, GNU parallel, report --fleet (fleet_test.sh).
add_test(NAME fleet.BatchPlanParallelAndDriftReport
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fleet_test.sh $<TARGET_FILE:maglev>)
math(EXPR MAGLEV_SCALED_TIMEOUT "300 * ${MAGLEV_TEST_TIME_SCALE}")
set_tests_properties(fleet.BatchPlanParallelAndDriftReport PROPERTIES TIMEOUT ${MAGLEV_SCALED_TIMEOUT})
# The bundled fleet on a real single-node Slurm started and stopped by the script (slurm_test.sh);
# skipped (exit 77) with the reason where slurm-wlm or munge is missing or a daemon cannot start.
add_test(NAME fleet.BundledFleetOnSlurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:maglev>)
set_tests_properties(fleet.BundledFleetOnSlurm PROPERTIES TIMEOUT ${MAGLEV_SCALED_TIMEOUT} SKIP_RETURN_CODE 77)
