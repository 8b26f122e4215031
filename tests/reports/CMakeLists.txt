# maglev::reports: regression logic, report content and self-containment, bad input, the
# rendered report in headless Chromium, and the regression report over the stored baselines.
find_package(ZLIB REQUIRED)  # the render test decodes Chromium's PNG screenshot
maglev_add_test(test_reports regression_test.cc report_test.cc render_test.cc png_image.cc height_uncertainty_test.cc
  LIBS maglev::reports ZLIB::ZLIB)
add_dependencies(test_reports maglev)

# One ctest per bundled dataset: rerun its jobs, compare with reports/baselines/<dataset>.json.
execute_process(COMMAND bash ${PROJECT_SOURCE_DIR}/reports/baselines/pipelines.sh --list
  OUTPUT_VARIABLE maglev_datasets OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
string(REPLACE "\n" ";" maglev_datasets "${maglev_datasets}")
foreach(dataset ${maglev_datasets})
  add_test(NAME reports.baseline.${dataset}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/baseline_test.sh $<TARGET_FILE:maglev> ${dataset})
  # 600 s: the ring's end-to-end jobs take ~2 min on a quiet 2-core machine, 5-8 min under load.
  math(EXPR MAGLEV_SCALED_TIMEOUT "600 * ${MAGLEV_TEST_TIME_SCALE}")
set_tests_properties(reports.baseline.${dataset} PROPERTIES TIMEOUT ${MAGLEV_SCALED_TIMEOUT})
endforeach()
