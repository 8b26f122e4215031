maglev_add_test(test_cli cli_test.cc outputs_test.cc fault_catalogue_test.cc interruption_test.cc)
add_dependencies(test_cli maglev)
# A fleet end to end: batch plan, GNU parallel, report --fleet (fleet_test.sh).
add_test(NAME fleet.BatchPlanParallelAndDriftReport
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fleet_test.sh $<TARGET_FILE:maglev>)
math(EXPR MAGLEV_SCALED_TIMEOUT "300 * ${MAGLEV_TEST_TIME_SCALE}")
set_tests_properties(fleet.BatchPlanParallelAndDriftReport PROPERTIES TIMEOUT ${MAGLEV_SCALED_TIMEOUT})
