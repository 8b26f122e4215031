target_sources(maglev_core PRIVATE progress.cc)
