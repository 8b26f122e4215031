# Calibration audits (bench/README.md, "Calibration"); run them with bench/calibration/run.sh.
add_executable(curve_fits_calibration curve_fits.cc)
target_link_libraries(curve_fits_calibration PRIVATE maglev::identify maglev_warnings)
# The ball levitator's converters rounded against expected in the fit (docs/ball_levitator.md §8).
add_executable(ball_quantisation_calibration ball_quantisation.cc)
target_link_libraries(ball_quantisation_calibration PRIVATE maglev::identify maglev_warnings)
target_compile_definitions(ball_quantisation_calibration PRIVATE MAGLEV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
