find_package(GTest REQUIRED)
include(GoogleTest)

# maglev_add_test(NAME src... [LIBS lib...]): one gtest executable per folder of suites.
function(maglev_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE maglev::core ${ARG_LIBS} maglev_warnings GTest::gtest_main
    nlohmann_json::nlohmann_json)  # tests parse the JSON the commands write
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(${name} PRIVATE
    MAGLEV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MAGLEV_CLI="$<TARGET_FILE:maglev>")
  math(EXPR MAGLEV_GTEST_TIMEOUT "600 * ${MAGLEV_TEST_TIME_SCALE}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${MAGLEV_GTEST_TIMEOUT})
endfunction()

add_subdirectory(common)
add_subdirectory(ring)
add_subdirectory(cli)
add_subdirectory(tuned_lc)
add_subdirectory(ball_levitator)
add_subdirectory(inductance)
add_subdirectory(identify)
add_subdirectory(rig)
add_subdirectory(reports)
add_subdirectory(results)
add_subdirectory(fuzz)
if(MAGLEV_SANITIZE)
  # The installed package is the Release artefact: a consumer of sanitized static libraries would
  # need the sanitizer runtime on its own link line, which the exported targets do not carry.
  add_test(NAME package.Skipped COMMAND sh -c
    "echo 'maglev: package tests skipped: a sanitized build (MAGLEV_SANITIZE); they run in the Release suite'; exit 77")
  set_tests_properties(package.Skipped PROPERTIES SKIP_RETURN_CODE 77)
else()
  add_subdirectory(package)
endif()
if(MAGLEV_PYTHON_BUILT)
  add_subdirectory(python)
else()
  # Reported by ctest as skipped (exit 77), with the reason.
  add_test(NAME python.Skipped COMMAND sh -c
    "echo 'maglev: Python tests skipped: the module was not built (pybind11 not found, MAGLEV_PYTHON=OFF or a sanitized build)'; exit 77")
  set_tests_properties(python.Skipped PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The folders' one-way dependency chain (docs/architecture.md).
add_test(NAME Architecture.IncludesRunOneWay COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture_test.sh)

# The lab-like ring traces (datasets/thomson_ring/traces): reproduced by their generator, and
# what identification makes of them.
add_test(NAME datasets.LabTraces
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/datasets/lab_traces_test.py $<TARGET_FILE:maglev>)
math(EXPR MAGLEV_SCALED_TIMEOUT "600 * ${MAGLEV_TEST_TIME_SCALE}")
set_tests_properties(datasets.LabTraces PROPERTIES TIMEOUT ${MAGLEV_SCALED_TIMEOUT})

# The bundled ball-levitator logs (datasets/ball_levitator/traces): reproduced by their generator.
add_test(NAME datasets.BallLevitatorReproduced
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/datasets/ball_levitator_test.py $<TARGET_FILE:maglev>)

# The lab-like ball-levitator logs (datasets/ball_levitator/lab_logs): reproduced by their
# generator, what they hold, and the generator's plant against maglev simulate.
add_test(NAME datasets.BallLabLogs
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/datasets/ball_lab_logs_test.py $<TARGET_FILE:maglev>)

# The bundled fleet (datasets/fleet): reproduced by its generator, and run end to end on GNU
# parallel (plan, parallel -j2, fleet report: the drifting rig and only it is flagged).
add_test(NAME datasets.FleetReproduced
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/datasets/fleet_test.py $<TARGET_FILE:maglev> reproduce)
add_test(NAME fleet.BundledFleetOnGnuParallel
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/datasets/fleet_test.py $<TARGET_FILE:maglev> run parallel)
set_tests_properties(datasets.FleetReproduced fleet.BundledFleetOnGnuParallel PROPERTIES TIMEOUT ${MAGLEV_SCALED_TIMEOUT})
