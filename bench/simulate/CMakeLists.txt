add_executable(simulate_bench simulate_bench.cc)
target_link_libraries(simulate_bench PRIVATE maglev::core maglev_warnings)

# How close each SUNDIALS integrator comes to the simulation target of 100x SciPy (bench/README.md).
add_executable(sundials_methods sundials_methods.cc)
target_link_libraries(sundials_methods PRIVATE maglev::core maglev_warnings SUNDIALS::arkode
                      SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint)

# The well-kept explicit integrators measured before DOP853 (bench/README.md): Boost.Odeint
# (header-only, libboost-dev) and, when libgsl-dev is installed, GSL's rk8pd. Bench-only: the
# project does not depend on GSL.
add_executable(explicit_candidates explicit_candidates.cc)
target_link_libraries(explicit_candidates PRIVATE maglev::core maglev_warnings)
find_package(GSL QUIET)
if(GSL_FOUND)
  target_link_libraries(explicit_candidates PRIVATE GSL::gsl)
  target_compile_definitions(explicit_candidates PRIVATE MAGLEV_BENCH_GSL)
endif()
# odeint's steppers copy work arrays before first use (boost/numeric/odeint, not ours).
target_compile_options(explicit_candidates PRIVATE -Wno-uninitialized -Wno-maybe-uninitialized)

# The compiled peer of `maglev simulate`: CVODES Adams (or BDF) on the same ring, its own code
# (bench/README.md, "Compiled CVODES peer"). Only SUNDIALS: no maglev code.
add_executable(cvodes_peer cvodes_peer.cc)
target_link_libraries(cvodes_peer PRIVATE maglev_warnings SUNDIALS::cvodes SUNDIALS::nvecserial
                      SUNDIALS::sunnonlinsolfixedpoint SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense)

# CSV writing, µs per row of six numbers: the shortest round-trip writer beside the former one.
add_executable(csv_format_bench csv_format_bench.cc)
target_link_libraries(csv_format_bench PRIVATE maglev::core maglev_warnings)
