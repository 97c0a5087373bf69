# granular-study (deal.II build only: it reads .prm files with ParameterHandler).
if(NOT TARGET granular-study)
  return()
endif()
add_executable(test_study test_parameters.cpp test_plan.cpp test_folder.cpp test_report.cpp test_smoke.cpp)
target_link_libraries(test_study PRIVATE granular_study GTest::gtest_main)
target_compile_definitions(test_study PRIVATE GRANULAR_STUDY_EXE="$<TARGET_FILE:granular-study>"
                                              GRANULAR_DEM_LAYER_EXE="$<TARGET_FILE:dem-layer>"
                                              GRANULAR_ORTHOFIT_EXE="$<TARGET_FILE:orthofit>"
                                              GRANULAR_STUDY_PRESETS="${PROJECT_SOURCE_DIR}/fit/study/presets")
add_dependencies(test_study granular-study)
gtest_discover_tests(test_study DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# fit/study/scripts/jackknife_fits.py on a tiny fit stage of its own.
if(GRANULAR_PYTHON)
  add_test(NAME study.JackknifeFitsScript
           COMMAND ${GRANULAR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_jackknife_fits.py
                   ${PROJECT_SOURCE_DIR}/fit/study/scripts/jackknife_fits.py $<TARGET_FILE:dem-layer> $<TARGET_FILE:orthofit>)
  set_tests_properties(study.JackknifeFitsScript PROPERTIES TIMEOUT 300)
endif()
# fit/study/scripts/position_correlation.py on a tiny ensemble of its own.
if(GRANULAR_PYTHON)
  add_test(NAME study.PositionCorrelationScript
           COMMAND ${GRANULAR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_position_correlation.py
                   ${PROJECT_SOURCE_DIR}/fit/study/scripts/position_correlation.py $<TARGET_FILE:dem-layer>)
  set_tests_properties(study.PositionCorrelationScript PROPERTIES TIMEOUT 300)
endif()
