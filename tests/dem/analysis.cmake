# dem/analysis tests (stiffness, linear response, modes, microstructure);
# included from tests/dem/CMakeLists.txt.
add_executable(test_dem_analysis
  ${CMAKE_CURRENT_LIST_DIR}/test_analysis_stiffness.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_modes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_micro.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_analysis_commands.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_coarse_fields.cpp)
target_link_libraries(test_dem_analysis PRIVATE dem_analysis dem_app GTest::gtest_main)
gtest_discover_tests(test_dem_analysis TEST_PREFIX dem. DISCOVERY_TIMEOUT 60)
