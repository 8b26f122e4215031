maglev_add_test(test_inductance
  test_special_functions.cc
  test_filament.cc
  test_geometry_curve.cc
  test_geometry_file.cc)
