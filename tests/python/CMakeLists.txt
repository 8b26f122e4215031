# The Python module's tests (pytest; docs/python.md): every verb, the errors, identify equal to
# the CLI's to the last bit, and the example of docs/python.md.
find_program(MAGLEV_PYTEST NAMES pytest-3 pytest)
if(MAGLEV_PYTEST)
  add_test(NAME python.Module
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.Module PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:maglev_python>;MAGLEV_CLI=$<TARGET_FILE:maglev>;MAGLEV_SOURCE_DIR=${PROJECT_SOURCE_DIR};MAGLEV_BUILD_DIR=${PROJECT_BINARY_DIR}")
else()
  add_test(NAME python.Module COMMAND sh -c
    "echo 'maglev: Python tests skipped: pytest not found (Debian: python3-pytest)'; exit 77")
  set_tests_properties(python.Module PROPERTIES SKIP_RETURN_CODE 77)
endif()
