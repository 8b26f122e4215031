maglev_add_test(test_common csv_test.cc csv_writer_test.cc toml_reader_test.cc trace_reader_test.cc waveform_test.cc
  dialects_test.cc mat_dialects.cc LIBS PkgConfig::MATIO)

# The generator of the .mat examples of datasets/dialects (docs/file_formats.md).
add_executable(maglev_make_mat_dialects make_mat_dialects.cc mat_dialects.cc)
target_link_libraries(maglev_make_mat_dialects PRIVATE maglev::core maglev_warnings PkgConfig::MATIO)
target_include_directories(maglev_make_mat_dialects PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
