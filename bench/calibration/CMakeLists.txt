# Calibration audits (bench/README.md, "Calibration"); run them with bench/calibration/run.sh.
add_executable(curve_fits_calibration curve_fits.cc)
target_link_libraries(curve_fits_calibration PRIVATE maglev::identify maglev_warnings)
