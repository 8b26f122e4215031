maglev_add_test(test_common csv_test.cc csv_writer_test.cc toml_reader_test.cc trace_reader_test.cc waveform_test.cc)
