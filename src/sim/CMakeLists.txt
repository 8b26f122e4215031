target_sources(maglev_core PRIVATE ode_integrator.cc waveform.cc)
