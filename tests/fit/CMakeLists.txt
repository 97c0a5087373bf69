# Tests of the orthotropic fit (fit_core).  Spectral model everywhere; one
# short FE test when the deal.II model is built.
add_executable(test_fit
  test_main.cpp
  test_coordinates.cpp
  test_profile_set.cpp
  test_profile_sampling.cpp
  test_misfit.cpp
  test_recovery.cpp
  test_user_grids.cpp
  test_uncertainty.cpp
  test_fe_polish.cpp
  test_cli.cpp
  test_graded_fit.cpp
  test_measured_profile.cpp
  test_load_part_fit.cpp
  test_buried_load_fit.cpp)
target_link_libraries(test_fit PRIVATE fit_core GTest::gtest nlohmann_json::nlohmann_json)
# test_cli.cpp runs the executables.
target_compile_definitions(test_fit PRIVATE ORTHOFIT_EXE="$<TARGET_FILE:orthofit>"
                                            MAKE_SYNTHETIC_EXE="$<TARGET_FILE:make-synthetic-profiles>")
add_dependencies(test_fit orthofit make-synthetic-profiles)
gtest_discover_tests(test_fit DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)

# Command lines: exit code AND output checked (check_cli.cmake; ctest's
# PASS_REGULAR_EXPRESSION alone would ignore the exit code).
#   fit_cli_test(NAME EXIT 0|nonzero|N OUTPUT regex [ONE_LINE_ERROR] [ABSENT paths] COMMAND exe args...)
# A bad command line or input: one line on stderr, and ABSENT lists the
# outputs it asked for, which must not exist afterwards (they are removed
# before the run).
function(fit_cli_test name)
  cmake_parse_arguments(T "ONE_LINE_ERROR" "EXIT;OUTPUT" "ABSENT;COMMAND" ${ARGN})
  list(JOIN T_COMMAND "@@" command)
  set(args -DCOMMAND=${command} -DEXIT=${T_EXIT} -DOUTPUT=${T_OUTPUT} -DONE_LINE_ERROR=${T_ONE_LINE_ERROR})
  if(T_ABSENT)
    list(JOIN T_ABSENT "@@" absent)
    list(APPEND args -DABSENT=${absent} -DCLEAN=${absent})
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${args} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake)
endfunction()

set(fit_data ${PROJECT_SOURCE_DIR}/data/synthetic)
set(out ${CMAKE_CURRENT_BINARY_DIR}/cli_out)

# orthofit on the shipped synthetic data (spectral model: fast).
fit_cli_test(fit_cli_help EXIT 0 OUTPUT "usage: orthofit" COMMAND $<TARGET_FILE:orthofit> --help)
fit_cli_test(fit_cli_main_spectral EXIT 0 OUTPUT "chi2/dof = [0-9.]+ \\(972 points\\)"
             COMMAND $<TARGET_FILE:orthofit> ${fit_data}/GG_alpha10 --model spectral --quiet --json ${out}/main/fit.json)
fit_cli_test(fit_cli_scan EXIT 0 OUTPUT "\n20,GG,"
             COMMAND $<TARGET_FILE:orthofit> --scan ${fit_data}/GG_scan --model spectral --quiet)
# Bad input: one line naming the problem, exit 1 (input) or 2 (command line),
# and no output folder or file.
fit_cli_test(fit_cli_missing_input EXIT 1 ONE_LINE_ERROR OUTPUT "orthofit: error: .*no such file or folder"
             ABSENT ${out}/missing
             COMMAND $<TARGET_FILE:orthofit> ${fit_data}/no_such_folder --json ${out}/missing/fit.json)
fit_cli_test(fit_cli_mixed_alpha EXIT 1 ONE_LINE_ERROR OUTPUT "orthofit: error: .*alpha_deg = 5 differs"
             ABSENT ${out}/mixed
             COMMAND $<TARGET_FILE:orthofit> ${fit_data}/GG_scan/alpha00 ${fit_data}/GG_scan/alpha05 --model spectral
                     --profiles-out ${out}/mixed/profiles)
fit_cli_test(fit_cli_bad_model EXIT 2 ONE_LINE_ERROR OUTPUT "orthofit: error: --model must be"
             ABSENT ${out}/bad_model
             COMMAND $<TARGET_FILE:orthofit> ${fit_data}/GG_alpha10 --model magic --json ${out}/bad_model/a/fit.json
                     --plot ${out}/bad_model/b/fit.png --profiles-out ${out}/bad_model/c)
fit_cli_test(fit_cli_bad_scan_subfolder EXIT 1 ONE_LINE_ERROR OUTPUT "orthofit: error: .*holds no profile_theta"
             ABSENT ${out}/bad_scan
             COMMAND $<TARGET_FILE:orthofit> --scan ${fit_data} --model spectral --quiet
                     --table ${out}/bad_scan/scan.csv --profiles-out ${out}/bad_scan/profiles)

# make-synthetic-profiles: good run (tests/fit/test_cli.cpp checks the files);
# bad input: one line, non-zero exit, no output folder.
set(msp $<TARGET_FILE:make-synthetic-profiles>)
fit_cli_test(fit_cli_synthetic_good EXIT 0 OUTPUT "wrote .*profile_theta\\+030.csv \\(162 points, int sigma_nn = 0.866"
             COMMAND ${msp} --out ${out}/synthetic_good --theta -30,30)
fit_cli_test(fit_cli_synthetic_negative_modulus EXIT 2 ONE_LINE_ERROR OUTPUT "make-synthetic-profiles: error: .*G"
             ABSENT ${out}/synthetic_bad COMMAND ${msp} --out ${out}/synthetic_bad --G-over-E1 -0.3)
fit_cli_test(fit_cli_synthetic_not_admissible EXIT 2 ONE_LINE_ERROR OUTPUT "make-synthetic-profiles: error: .*nu21"
             ABSENT ${out}/synthetic_bad COMMAND ${msp} --out ${out}/synthetic_bad --E2-over-E1 0.6 --nu21 0.9)
fit_cli_test(fit_cli_synthetic_nan EXIT 2 ONE_LINE_ERROR OUTPUT "make-synthetic-profiles: error: .*tau"
             ABSENT ${out}/synthetic_bad COMMAND ${msp} --out ${out}/synthetic_bad --tau nan)
fit_cli_test(fit_cli_synthetic_theta_90 EXIT 2 ONE_LINE_ERROR OUTPUT "make-synthetic-profiles: error: theta = 90 deg"
             ABSENT ${out}/synthetic_bad COMMAND ${msp} --out ${out}/synthetic_bad --theta 0,90)
# An output folder below a regular file cannot be made (also as root).
fit_cli_test(fit_cli_synthetic_unwritable EXIT 1 ONE_LINE_ERROR OUTPUT "make-synthetic-profiles: error: cannot create"
             COMMAND ${msp} --out ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt/synthetic)
# --model graded: its options are checked before any fit, and before any output folder.
fit_cli_test(fit_cli_graded_bad_family EXIT 2 ONE_LINE_ERROR OUTPUT "orthofit: error: --grading must be"
             ABSENT ${out}/graded COMMAND $<TARGET_FILE:orthofit> ${fit_data}/GG_alpha10 --model graded --grading magic
                                         --residuals ${out}/graded/residuals.csv)
fit_cli_test(fit_cli_graded_scan_no_residuals EXIT 2 ONE_LINE_ERROR
             OUTPUT "orthofit: error: --residuals is for one alpha \\(no --scan\\)"
             COMMAND $<TARGET_FILE:orthofit> ${fit_data}/GG_scan --scan --model graded --grading linear --residuals ${out}/r.csv)
fit_cli_test(fit_cli_graded_no_axis_start EXIT 2 ONE_LINE_ERROR OUTPUT "orthofit: error: --axis-starts must be >= 1, got 0"
             COMMAND $<TARGET_FILE:orthofit> ${fit_data}/GG_alpha10 --model graded --grading linear --axis-starts 0)
fit_cli_test(fit_cli_grading_needs_graded EXIT 2 ONE_LINE_ERROR
             OUTPUT "orthofit: error: --grading, --residuals, --axis-starts, --profile, --height-profile and --profile-quantity are for --model graded"
             COMMAND $<TARGET_FILE:orthofit> ${fit_data}/GG_alpha10 --model spectral --grading power)
# The family that follows a measured profile needs one, and no other takes one.
fit_cli_test(fit_cli_measured_needs_profile EXIT 2 ONE_LINE_ERROR
             OUTPUT "orthofit: error: --grading measured follows a measured profile: give --height-profile"
             COMMAND $<TARGET_FILE:orthofit> ${fit_data}/GG_alpha10 --model graded --grading measured)
fit_cli_test(fit_cli_profile_needs_measured EXIT 2 ONE_LINE_ERROR
             OUTPUT "orthofit: error: --height-profile is for --grading measured or fabric"
             COMMAND $<TARGET_FILE:orthofit> ${fit_data}/GG_alpha10 --model graded --grading linear --height-profile x.csv)
fit_cli_test(fit_cli_quantity_needs_measured EXIT 2 ONE_LINE_ERROR
             OUTPUT "orthofit: error: --profile-quantity is for --grading measured"
             COMMAND $<TARGET_FILE:orthofit> ${fit_data}/GG_alpha10 --model graded --grading fabric --height-profile x.csv
                     --profile-quantity Z)
# Every folder's profile is read before the first fit: a missing file stops the scan at once, with no table
# (the graded model needs the deal.II build: without it orthofit refuses it first).
if(TARGET fem_fe)
  fit_cli_test(fit_cli_measured_missing_file EXIT 1 ONE_LINE_ERROR OUTPUT "orthofit: error: cannot open table '.*absent.csv'"
               ABSENT ${out}/measured
               COMMAND $<TARGET_FILE:orthofit> --scan ${fit_data}/GG_scan --model graded --grading measured
                       --height-profile ${out}/absent.csv --table ${out}/measured/scan.csv)
endif()

if(TARGET crosscheck_core)
  include(crosscheck.cmake)
endif()

# fit/scripts/plot_scan.py: the error bars from a jackknife table (--errors).
if(GRANULAR_PYTHON)
  add_test(NAME fit.PlotScanErrors
           COMMAND ${GRANULAR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_scan.py ${PROJECT_SOURCE_DIR}/fit/scripts/plot_scan.py)
endif()
