# crosscheck tests (fit/crosscheck, deal.II build); included from tests/fit/CMakeLists.txt.
add_executable(test_crosscheck ${CMAKE_CURRENT_LIST_DIR}/crosscheck/test_crosscheck.cpp)
target_link_libraries(test_crosscheck PRIVATE crosscheck_core dem_analysis GTest::gtest)
target_compile_definitions(test_crosscheck PRIVATE CROSSCHECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_crosscheck DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
