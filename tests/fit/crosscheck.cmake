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
# local-stiffness end to end: the fields of the two shipped GG 10 deg packings
# (dem-layer fields, two theta, about 4 s each), their bands, the control and
# the base profiles' prediction.  The fitted layer's chi2 on data/dem/GG_alpha10
# is orthofit's own (data/dem/scan_GG.csv: chi2_per_dof 8.391 over 3130 - 4, so
# 8.380 per point).
foreach(r 0 1)
  fit_cli_test(local_stiffness_fields_r${r} EXIT 0 OUTPUT "wrote .*fields_theta\\+030.csv"
               COMMAND $<TARGET_FILE:dem-layer> fields ${PROJECT_SOURCE_DIR}/data/dem/GG_alpha10/snapshots/r00000${r}.snap
                       --theta -30,30 --w 3 --w-n 3 --step 1 --out ${ls_out}/fields/r${r})
  set_tests_properties(local_stiffness_fields_r${r} PROPERTIES FIXTURES_SETUP local_stiffness_fields)
endforeach()
fit_cli_test(local_stiffness_end_to_end EXIT 0
             OUTPUT "GG alpha 10, 2 packings, w = 3 <d>.*0.10-0.30: tau.*base profiles, layered: chi2 / point.*fitted homogeneous: chi2 / point 8\\.38 "
             COMMAND $<TARGET_FILE:local-stiffness> ${ls_out}/fields/r0 ${ls_out}/fields/r1
                     --fit ${PROJECT_SOURCE_DIR}/data/dem/scan_GG.csv --profiles ${PROJECT_SOURCE_DIR}/data/dem/GG_alpha10
                     --out ${ls_out}/end_to_end --no-plot --quiet)
fit_cli_test(local_stiffness_cli_profiles_of_another_alpha EXIT 1 ONE_LINE_ERROR
             OUTPUT "local-stiffness: error: .*GG_alpha00: its profiles are of GG alpha 0, the fields of GG alpha 10"
             ABSENT ${ls_out}/other_alpha
             COMMAND $<TARGET_FILE:local-stiffness> ${ls_out}/fields/r0 ${ls_out}/fields/r1
                     --profiles ${PROJECT_SOURCE_DIR}/data/dem/GG_alpha00 --out ${ls_out}/other_alpha --quiet)
set_tests_properties(local_stiffness_end_to_end local_stiffness_cli_profiles_of_another_alpha
                     PROPERTIES FIXTURES_REQUIRED local_stiffness_fields)
