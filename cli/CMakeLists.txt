# The `maglev` command line: a thin layer that parses, calls one library function, prints.
# Each subcommand lives in its own cmd_<name>.cc with Register<Name>(CLI::App&).
add_executable(maglev main.cc cmd_simulate.cc cmd_equilibrium.cc cmd_roots.cc cmd_design.cc cmd_inductance.cc
  cmd_fit.cc cmd_identify.cc cmd_validate.cc cmd_report.cc cmd_batch.cc cmd_plan.cc plan_file.cc trace_options.cc)
target_link_libraries(maglev PRIVATE maglev::core maglev_warnings CLI11::CLI11)
foreach(lib maglev_identify maglev_design maglev_reports)
  if(TARGET ${lib})
    target_link_libraries(maglev PRIVATE ${lib})
  endif()
endforeach()
