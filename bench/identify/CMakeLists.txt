# The ring's forward sensitivities with DOP853 and with CVODES (bench/README.md, Identification).
add_executable(sensitivity_integrators sensitivity_integrators.cc)
target_link_libraries(sensitivity_integrators PRIVATE maglev::core maglev_warnings)

# The compiled peer of `maglev identify` on this bench: CVODES with forward sensitivities from
# ceres::Jet, events with the sensitivity jumps, Ceres' Levenberg-Marquardt (bench/README.md,
# "Compiled CVODES peer"). SUNDIALS and Ceres only: no maglev code.
add_executable(cvodes_identify_peer cvodes_identify_peer.cc)
target_link_libraries(cvodes_identify_peer PRIVATE maglev_warnings Ceres::ceres SUNDIALS::cvodes
                      SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint)
