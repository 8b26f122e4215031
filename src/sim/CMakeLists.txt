target_sources(maglev_core PRIVATE dop853.cc ode_integrator.cc waveform.cc)
