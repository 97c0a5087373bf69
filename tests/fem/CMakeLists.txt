# Tests of the deal.II-free continuum models (half-space, spectral layer).
# (filled in by the owner of fem/models)

if(GRANULAR_WITH_DEALII)
  add_subdirectory(fe)
endif()
