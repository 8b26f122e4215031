# Benchmarks: each folder pairs a maglev timing with its peer baseline (see bench/README.md).
add_subdirectory(design)
add_subdirectory(simulate)
add_subdirectory(identify)
add_subdirectory(inductance)
add_subdirectory(calibration)
