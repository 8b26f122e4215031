# Sources of this folder are added to maglev_core with target_sources(maglev_core PRIVATE ...).
