# Tests of the orthotropic fit (fit_core).  Spectral model everywhere; one
# short FE test when the deal.II model is built.
add_executable(test_fit
  test_main.cpp
  test_coordinates.cpp
  test_profile_set.cpp
  test_misfit.cpp
  test_recovery.cpp
  test_uncertainty.cpp
  test_fe_polish.cpp)
target_link_libraries(test_fit PRIVATE fit_core GTest::gtest)
gtest_discover_tests(test_fit DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
