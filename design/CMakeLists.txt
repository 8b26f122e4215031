# maglev::design — NLopt gain search on the closed-loop polynomial, verification runs, and the
# experiment search of maglev plan --search (on maglev::identify's predicted precision).
add_library(maglev_design STATIC)
add_library(maglev::design ALIAS maglev_design)
target_include_directories(maglev_design PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/..>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(maglev_design PUBLIC maglev::core maglev::identify PRIVATE $<BUILD_INTERFACE:maglev_warnings> NLopt::nlopt)
target_sources(maglev_design PRIVATE ball_gain_design.cc ball_loop.cc lc_loop.cc frequency_margins.cc ball_identified_sets.cc gain_design.cc verify.cc identified_sets.cc experiment_search.cc)
