# maglev::reports — HTML reports and regression comparison against stored baselines.
# Plots are drawn by gnuplot (a run-time dependency, Debian's gnuplot-nox) as inline SVG.
add_library(maglev_reports STATIC)
add_library(maglev::reports ALIAS maglev_reports)
target_include_directories(maglev_reports PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(maglev_reports PUBLIC maglev::core PRIVATE $<BUILD_INTERFACE:maglev_warnings> tomlplusplus::tomlplusplus)
target_sources(maglev_reports PRIVATE
  result_file.cc quantities.cc tolerances.cc regression.cc
  gnuplot.cc plot.cc series_data.cc html.cc rig_models.cc height_uncertainty.cc height_disagreement.cc report_context.cc report.cc
  fleet_report.cc section_summary.cc section_plan.cc section_rig.cc section_parameters.cc section_profiles.cc section_traces.cc section_goodness.cc section_mz.cc section_heights.cc
  section_poles.cc section_verification.cc section_regression.cc goal_table.cc)
