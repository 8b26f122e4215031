# Result structs of every command and their one serialisation layer. Sources join maglev_core.
target_sources(maglev_core PRIVATE fit_report.cc results_json.cc results_text.cc)
