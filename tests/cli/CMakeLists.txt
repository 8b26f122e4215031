maglev_add_test(test_cli cli_test.cc outputs_test.cc fault_catalogue_test.cc interruption_test.cc)
add_dependencies(test_cli maglev)
