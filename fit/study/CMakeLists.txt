# Where the time of one ensemble angle goes (plain C++, any build).
add_executable(bench_study_cost bench/bench_study_cost.cpp)
target_link_libraries(bench_study_cost PRIVATE dem_app dem_response dem_core granular_io)

# granular-study: the whole study in one command.  Plain C++ but for the one
# TU that reads the .prm files with deal.II's ParameterHandler, hence only
# in the deal.II build.
if(NOT GRANULAR_WITH_DEALII)
  return()
endif()
add_library(granular_study
  src/study_parameters.cc
  src/study_plan.cpp
  src/study_folder.cpp
  src/stage_commands.cpp
  src/cost_model.cpp
  src/subprocess.cpp
  src/study_runner.cpp
  src/study_report.cpp
  src/folder_lock.cpp)
target_include_directories(granular_study PUBLIC include)
deal_ii_setup_target(granular_study)
target_link_libraries(granular_study granular_io fit_catalog)
# The executables it runs, found in the build tree when not beside it.
target_compile_definitions(granular_study PRIVATE
  GRANULAR_STUDY_DEM_LAYER="$<TARGET_FILE:dem-layer>" GRANULAR_STUDY_ORTHOFIT="$<TARGET_FILE:orthofit>")

add_executable(granular-study app/granular_study.cpp)
target_link_libraries(granular-study PRIVATE granular_study)
target_compile_definitions(granular-study PRIVATE GRANULAR_STUDY_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/presets")
# A study runs them: building granular-study builds them.
add_dependencies(granular-study dem-layer orthofit)
