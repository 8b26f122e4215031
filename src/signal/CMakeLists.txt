# Signal processing of measured channels: smoothing and noise estimates. Sources join maglev_core.
target_sources(maglev_core PRIVATE whittaker_smoother.cc noise_estimate.cc)
