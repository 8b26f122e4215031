# The results layer: every result kind written and read back, and the reader's errors.
maglev_add_test(test_results results_json_test.cc)
add_dependencies(test_results maglev)  # runs the CLI
