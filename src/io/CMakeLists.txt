target_sources(maglev_core PRIVATE toml_reader.cc csv.cc csv_writer.cc atomic_file.cc model_system.cc file_hash.cc trace_reader.cc units.cc output_set.cc fleet_manifest.cc)
