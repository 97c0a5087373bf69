# crosscheck tests (fit/crosscheck, deal.II build); included from tests/fit/CMakeLists.txt.
add_executable(test_crosscheck ${CMAKE_CURRENT_LIST_DIR}/crosscheck/test_crosscheck.cpp
                               ${CMAKE_CURRENT_LIST_DIR}/crosscheck/test_local_stiffness.cpp)
target_link_libraries(test_crosscheck PRIVATE crosscheck_core dem_analysis GTest::gtest)
target_compile_definitions(test_crosscheck PRIVATE CROSSCHECK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_crosscheck DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The command line: help, and bad input (one line, exit 1 for input, 2 for usage, no output folder).
set(cc_out ${CMAKE_CURRENT_BINARY_DIR}/crosscheck_out)
fit_cli_test(crosscheck_cli_help EXIT 0 OUTPUT "usage: crosscheck" COMMAND $<TARGET_FILE:crosscheck> --help)
fit_cli_test(crosscheck_cli_missing_fields EXIT 1 ONE_LINE_ERROR OUTPUT "crosscheck: error: .*no_such_fields: cannot open the folder"
             ABSENT ${cc_out}/missing
             COMMAND $<TARGET_FILE:crosscheck> ${cc_out}/no_such_fields --fit ${PROJECT_SOURCE_DIR}/data/dem/scan_GG.csv
                     --out ${cc_out}/missing)
fit_cli_test(crosscheck_cli_needs_fit EXIT 2 ONE_LINE_ERROR OUTPUT "crosscheck: error: --fit FILE is required"
             ABSENT ${cc_out}/no_fit COMMAND $<TARGET_FILE:crosscheck> ${cc_out} --out ${cc_out}/no_fit)
# local-stiffness: help and bad input (one line, no output folder).
set(ls_out ${CMAKE_CURRENT_BINARY_DIR}/local_stiffness_out)
fit_cli_test(local_stiffness_cli_help EXIT 0 OUTPUT "usage: local-stiffness" COMMAND $<TARGET_FILE:local-stiffness> --help)
fit_cli_test(local_stiffness_cli_missing_fields EXIT 1 ONE_LINE_ERROR
             OUTPUT "local-stiffness: error: .*no_such_fields: cannot open the folder" ABSENT ${ls_out}/missing
             COMMAND $<TARGET_FILE:local-stiffness> ${ls_out}/no_such_fields --out ${ls_out}/missing)
fit_cli_test(local_stiffness_cli_bad_bands EXIT 2 ONE_LINE_ERROR
             OUTPUT "local-stiffness: error: --bands must increase within \\[0, 1\\]" ABSENT ${ls_out}/bands
             COMMAND $<TARGET_FILE:local-stiffness> ${ls_out} --bands 0.5,0.3 --out ${ls_out}/bands)
