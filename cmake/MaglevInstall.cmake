# `cmake --install`: the CLI, the four static libraries with their public headers, and the
# package files maglevConfig.cmake / maglevConfigVersion.cmake / maglevTargets.cmake, so that a
# consumer writes find_package(maglev) and links maglev::core, maglev::identify, maglev::design
# or maglev::reports (docs/library.md). Internal headers (templated dynamics, Ceres problems,
# report sections) are not installed. Two install components, one Debian package each
# (cmake/MaglevPackage.cmake): `maglev` the CLI, `dev` the libraries, headers and package files.
include(CMakePackageConfigHelpers)

set(MAGLEV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/maglev)
set(MAGLEV_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/maglev)

# The public headers (docs/library.md) and what they include, by path under their library's
# include folder. A consumer includes them as <maglev/ring/ring_model.h>, <maglev/identify/curve_fits.h>.
set(MAGLEV_PUBLIC_HEADERS_CORE
  common/command_line.h common/errors.h common/progress.h common/scalar.h
  io/atomic_file.h io/csv.h io/fleet_manifest.h io/model_system.h io/output_set.h io/toml_reader.h io/trace_reader.h
  rig/registry.h rig/rig.h rig/trace.h
  ring/mutual_inductance.h ring/ring_equilibrium.h ring/ring_model.h ring/ring_parameters.h
  ring/ring_simulation.h
  sim/ode_integrator.h sim/waveform.h
  tuned_lc/characteristic.h tuned_lc/model.h tuned_lc/polynomial.h tuned_lc/simulation.h
  tuned_lc/static_state.h
  inductance/filament.h inductance/geometry.h inductance/geometry_curve.h inductance/z_grid.h
  results/ball_design_result.h results/command_results.h results/fit_report.h results/loop_margins.h
  results/plan_result.h
  results/results_json.h results/results_text.h)
set(MAGLEV_PUBLIC_HEADERS_IDENTIFY
  identify/curve_fits.h identify/experiment_plan.h identify/identify_request.h
  identify/measurement_noise.h identify/parameter_bounds.h identify/profile_likelihood.h identify/solver_log.h
  identify/trace_identification.h identify/trace_least_squares.h identify/trace_inputs.h)
set(MAGLEV_PUBLIC_HEADERS_DESIGN design/experiment_search.h design/gain_design.h design/identified_sets.h
  design/verify.h)
set(MAGLEV_PUBLIC_HEADERS_REPORTS
  reports/fleet_report.h reports/quantities.h reports/regression.h reports/report.h
  reports/result_file.h reports/tolerances.h)

# Each is installed as rewritten by cmake/install_header.cmake (its includes as <maglev/...>).
set(MAGLEV_HEADER_COPIES)
function(maglev_install_headers base)
  foreach(header ${ARGN})
    get_filename_component(dir ${header} DIRECTORY)
    set(copy ${PROJECT_BINARY_DIR}/include/maglev/${header})
    add_custom_command(OUTPUT ${copy}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/include/maglev/${dir}
      COMMAND ${CMAKE_COMMAND} -DIN=${base}/${header} -DOUT=${copy} -P ${CMAKE_CURRENT_LIST_DIR}/install_header.cmake
      DEPENDS ${base}/${header} ${CMAKE_CURRENT_LIST_DIR}/install_header.cmake VERBATIM)
    list(APPEND MAGLEV_HEADER_COPIES ${copy})
    install(FILES ${copy} DESTINATION ${MAGLEV_INSTALL_INCLUDEDIR}/${dir} COMPONENT dev)
  endforeach()
  set(MAGLEV_HEADER_COPIES ${MAGLEV_HEADER_COPIES} PARENT_SCOPE)
endfunction()
maglev_install_headers(${PROJECT_SOURCE_DIR}/src ${MAGLEV_PUBLIC_HEADERS_CORE})
maglev_install_headers(${PROJECT_SOURCE_DIR} ${MAGLEV_PUBLIC_HEADERS_IDENTIFY}
  ${MAGLEV_PUBLIC_HEADERS_DESIGN} ${MAGLEV_PUBLIC_HEADERS_REPORTS})
add_custom_target(maglev_installed_headers ALL DEPENDS ${MAGLEV_HEADER_COPIES})
# The list of installed headers, for tests/package/headers_test.sh (each compiles alone).
string(REPLACE ";" "\n" MAGLEV_HEADER_LIST "${MAGLEV_PUBLIC_HEADERS_CORE};${MAGLEV_PUBLIC_HEADERS_IDENTIFY};${MAGLEV_PUBLIC_HEADERS_DESIGN};${MAGLEV_PUBLIC_HEADERS_REPORTS}")
file(WRITE ${PROJECT_BINARY_DIR}/include/installed_headers.txt "${MAGLEV_HEADER_LIST}\n")

set_target_properties(maglev_core PROPERTIES EXPORT_NAME core)
set_target_properties(maglev_identify PROPERTIES EXPORT_NAME identify)
set_target_properties(maglev_design PROPERTIES EXPORT_NAME design)
set_target_properties(maglev_reports PROPERTIES EXPORT_NAME reports)
install(TARGETS maglev_core maglev_identify maglev_design maglev_reports EXPORT maglevTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(TARGETS maglev RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT maglev)
install(EXPORT maglevTargets NAMESPACE maglev:: DESTINATION ${MAGLEV_INSTALL_CMAKEDIR} COMPONENT dev)

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/maglevConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/maglevConfig.cmake INSTALL_DESTINATION ${MAGLEV_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/maglevConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/maglevConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/maglevConfigVersion.cmake
  DESTINATION ${MAGLEV_INSTALL_CMAKEDIR} COMPONENT dev)

# The licence (debian/copyright format) in each package's doc folder (lintian: copyright-file).
install(FILES ${CMAKE_CURRENT_LIST_DIR}/copyright DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/maglev COMPONENT maglev)
install(FILES ${CMAKE_CURRENT_LIST_DIR}/copyright DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/libmaglev-dev
  COMPONENT dev)

# A man page per command (help2man from each command's --help) and the bash completion, both
# generated from the built CLI so that they cannot drift from it.
find_program(MAGLEV_HELP2MAN help2man)
set(MAGLEV_MAN_DIR ${PROJECT_BINARY_DIR}/man)
set(MAGLEV_COMPLETION ${PROJECT_BINARY_DIR}/completion/maglev)
if(MAGLEV_HELP2MAN)
  add_custom_command(OUTPUT ${MAGLEV_MAN_DIR}/maglev.1.gz
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${MAGLEV_MAN_DIR}
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/make_manpages.sh $<TARGET_FILE:maglev> ${MAGLEV_MAN_DIR} ${PROJECT_VERSION}
    DEPENDS maglev ${CMAKE_CURRENT_LIST_DIR}/make_manpages.sh
    COMMENT "man pages of maglev (help2man)" VERBATIM)
  add_custom_target(maglev_man ALL DEPENDS ${MAGLEV_MAN_DIR}/maglev.1.gz)
  install(DIRECTORY ${MAGLEV_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT maglev)
else()
  message(STATUS "maglev: man pages skipped: help2man not found (Debian: help2man, scripts/setup.sh)")
endif()
add_custom_command(OUTPUT ${MAGLEV_COMPLETION}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/completion
  COMMAND bash -c "bash \"$0\" \"$1\" > \"$2.tmp\" && mv \"$2.tmp\" \"$2\""
    ${CMAKE_CURRENT_LIST_DIR}/make_completion.sh $<TARGET_FILE:maglev> ${MAGLEV_COMPLETION}
  DEPENDS maglev ${CMAKE_CURRENT_LIST_DIR}/make_completion.sh
  COMMENT "bash completion of maglev" VERBATIM)
add_custom_target(maglev_completion ALL DEPENDS ${MAGLEV_COMPLETION})
install(FILES ${MAGLEV_COMPLETION} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
  COMPONENT maglev)
