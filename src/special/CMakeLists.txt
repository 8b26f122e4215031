# Sources of this folder are added to maglev_core with target_sources(maglev_core PRIVATE ...).
target_sources(maglev_core PRIVATE gauss_legendre.cc scaled_bessel.cc struve.cc bessel_integrals.cc
  complex_bessel.cc)
