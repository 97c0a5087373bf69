# Tests of the deal.II-free continuum models (half-space, spectral layer).
add_executable(test_continuum_models test_halfspace.cpp test_spectral_layer.cpp test_buried_force.cpp
                                     test_height_profile.cpp)
target_link_libraries(test_continuum_models PRIVATE fem_models GTest::gtest_main)
gtest_discover_tests(test_continuum_models DISCOVERY_TIMEOUT 60)

if(GRANULAR_WITH_DEALII)
  add_subdirectory(fe)
endif()
