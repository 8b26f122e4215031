# The rig interface and the registry of rigs. Sources join maglev_core.
target_sources(maglev_core PRIVATE registry.cc)
