add_executable(simulate_bench simulate_bench.cc)
target_link_libraries(simulate_bench PRIVATE maglev::core maglev_warnings)

# How close each SUNDIALS integrator comes to the simulation target of 100x SciPy (bench/README.md).
add_executable(sundials_methods sundials_methods.cc)
target_link_libraries(sundials_methods PRIVATE maglev::core maglev_warnings SUNDIALS::arkode
                      SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint)
