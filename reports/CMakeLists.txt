# maglev::reports — HTML reports and regression comparison against stored baselines.
add_library(maglev_reports STATIC)
add_library(maglev::reports ALIAS maglev_reports)
target_include_directories(maglev_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(maglev_reports PUBLIC maglev::core PRIVATE maglev_warnings)
