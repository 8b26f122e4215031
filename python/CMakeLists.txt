# The Python module `maglev` (docs/python.md), one translation unit over the four libraries.
# From the build tree: PYTHONPATH=<build>/python. `cmake --install` puts it in the Python's
# site-packages folder under the prefix (component python; not in the Debian package).
pybind11_add_module(maglev_python NO_EXTRAS maglev_module.cc)  # NO_EXTRAS: no LTO (link time)
set_target_properties(maglev_python PROPERTIES OUTPUT_NAME maglev
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(maglev_python PRIVATE maglev::core maglev::identify maglev::design maglev::reports
  maglev_warnings)
if(NOT DEFINED MAGLEV_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
      "import sysconfig; print(sysconfig.get_path('platlib', vars={'platbase': '', 'base': ''}).lstrip('/'))"
    OUTPUT_VARIABLE MAGLEV_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
endif()
install(TARGETS maglev_python LIBRARY DESTINATION ${MAGLEV_PYTHON_INSTALL_DIR} COMPONENT python)
# The module is a shared object linking the static libraries: they are compiled as PIC (the
# executables that link them too are unaffected).
set_target_properties(maglev_core maglev_identify maglev_design maglev_reports PROPERTIES
  POSITION_INDEPENDENT_CODE ON)
