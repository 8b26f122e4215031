# Sources of this folder are added to maglev_core with target_sources(maglev_core PRIVATE ...).
target_sources(maglev_core PRIVATE filament.cc geometry.cc spectrum.cc spectral_table.cc chebyshev_fourier.cc geometry_curve.cc
  z_grid.cc)
