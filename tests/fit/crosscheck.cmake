# crosscheck tests (fit/crosscheck, deal.II build); included from tests/fit/CMakeLists.txt.
add_executable(test_crosscheck ${CMAKE_CURRENT_LIST_DIR}/crosscheck/test_crosscheck.cpp)
target_link_libraries(test_crosscheck PRIVATE crosscheck_core dem_analysis GTest::gtest)
target_compile_definitions(test_crosscheck PRIVATE CROSSCHECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_crosscheck DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
add_test(NAME crosscheck_cli_help COMMAND crosscheck --help)
set_tests_properties(crosscheck_cli_help PROPERTIES PASS_REGULAR_EXPRESSION "usage: crosscheck")
add_test(NAME crosscheck_cli_missing_fields COMMAND crosscheck ${CMAKE_CURRENT_BINARY_DIR}/no_such_fields
         --fit ${PROJECT_SOURCE_DIR}/data/dem/scan_GG.csv --out ${CMAKE_CURRENT_BINARY_DIR}/crosscheck_never)
set_tests_properties(crosscheck_cli_missing_fields PROPERTIES PASS_REGULAR_EXPRESSION
                     "crosscheck: error: .*no_such_fields: cannot open the folder")
