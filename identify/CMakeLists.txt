# maglev::identify — Ceres problems: curve fits and the one trace-identification engine over
# the rig interface (ODE in the loop), uncertainty.
# Ceres autodiff lives only in this library's translation units.
add_library(maglev_identify STATIC)
add_library(maglev::identify ALIAS maglev_identify)
target_include_directories(maglev_identify PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(maglev_identify PUBLIC maglev::core PRIVATE $<BUILD_INTERFACE:maglev_warnings> Ceres::ceres)
target_sources(maglev_identify PRIVATE
  uncertainty.cc curve_fits.cc measurement_noise.cc
  trace_identification.cc experiment_plan.cc goodness_of_fit.cc parameter_bounds.cc trace_least_squares.cc missing_channels.cc
  profile_likelihood.cc solver_log.cc trace_inputs.cc identify_request.cc)
