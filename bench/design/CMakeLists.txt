add_executable(bench_design bench_design.cc)
target_link_libraries(bench_design PRIVATE maglev::design maglev_warnings nlohmann_json::nlohmann_json)
add_executable(bench_ball_design bench_ball_design.cc)
target_link_libraries(bench_ball_design PRIVATE maglev::design maglev_warnings nlohmann_json::nlohmann_json)
