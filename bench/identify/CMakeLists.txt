# The ring's forward sensitivities with DOP853 and with CVODES (bench/README.md, Identification).
add_executable(sensitivity_integrators sensitivity_integrators.cc)
target_link_libraries(sensitivity_integrators PRIVATE maglev::core maglev_warnings)
