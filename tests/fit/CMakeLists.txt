# Tests of the orthotropic fit (fit_core).  Spectral model everywhere; one
# short FE test when the deal.II model is built.
add_executable(test_fit
  test_main.cpp
  test_coordinates.cpp
  test_profile_set.cpp
  test_misfit.cpp
  test_recovery.cpp
  test_uncertainty.cpp
  test_fe_polish.cpp
  test_graded_fit.cpp)
target_link_libraries(test_fit PRIVATE fit_core GTest::gtest)
gtest_discover_tests(test_fit DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)

# The command line, on the shipped synthetic data (spectral model: fast).
set(fit_data ${PROJECT_SOURCE_DIR}/data/synthetic)
add_test(NAME fit_cli_help COMMAND orthofit --help)
set_tests_properties(fit_cli_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: orthofit")
add_test(NAME fit_cli_main_spectral
         COMMAND orthofit ${fit_data}/GG_alpha10 --model spectral --quiet --json ${CMAKE_CURRENT_BINARY_DIR}/cli_fit.json)
set_tests_properties(fit_cli_main_spectral PROPERTIES PASS_REGULAR_EXPRESSION "chi2/dof = [0-9.]+ \\(972 points\\)")
add_test(NAME fit_cli_scan COMMAND orthofit --scan ${fit_data}/GG_scan --model spectral --quiet)
set_tests_properties(fit_cli_scan PROPERTIES PASS_REGULAR_EXPRESSION "\n20,GG,")
# Bad input: one line naming the problem (the non-zero exit is what prints "error:").
add_test(NAME fit_cli_missing_input COMMAND orthofit ${fit_data}/no_such_folder)
set_tests_properties(fit_cli_missing_input PROPERTIES PASS_REGULAR_EXPRESSION "orthofit: error: .*no such file or folder")
add_test(NAME fit_cli_mixed_alpha COMMAND orthofit ${fit_data}/GG_scan/alpha00 ${fit_data}/GG_scan/alpha05 --model spectral)
set_tests_properties(fit_cli_mixed_alpha PROPERTIES PASS_REGULAR_EXPRESSION "orthofit: error: .*alpha_deg = 5 differs")
add_test(NAME fit_cli_bad_model COMMAND orthofit ${fit_data}/GG_alpha10 --model magic)
set_tests_properties(fit_cli_bad_model PROPERTIES PASS_REGULAR_EXPRESSION "orthofit: error: --model must be")
# --model graded: its options are checked before any fit.
add_test(NAME fit_cli_graded_bad_family COMMAND orthofit ${fit_data}/GG_alpha10 --model graded --grading magic)
set_tests_properties(fit_cli_graded_bad_family PROPERTIES PASS_REGULAR_EXPRESSION "orthofit: error: --grading must be")
add_test(NAME fit_cli_grading_needs_graded COMMAND orthofit ${fit_data}/GG_alpha10 --model spectral --grading power)
set_tests_properties(fit_cli_grading_needs_graded PROPERTIES PASS_REGULAR_EXPRESSION "orthofit: error: --grading and --residuals are for --model graded")

if(TARGET crosscheck_core)
  include(crosscheck.cmake)
endif()
