# DEM tests: engine, preparation, snapshots, response, ensemble.  The
# dem/analysis tests (test_analysis*, test_modes*, test_micro*) build into
# their own executable from analysis.cmake.
file(GLOB DEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(FILTER DEM_TEST_SOURCES EXCLUDE REGEX "/test_(analysis|modes|micro|dem_layer_cli)[^/]*\\.cpp$")
add_executable(test_dem ${DEM_TEST_SOURCES})
target_link_libraries(test_dem PRIVATE dem_response dem_analysis dem_core GTest::gtest_main)
gtest_discover_tests(test_dem TEST_PREFIX dem. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# The dem-layer executable as a user runs it.
add_executable(test_dem_layer_cli test_dem_layer_cli.cpp)
target_link_libraries(test_dem_layer_cli PRIVATE dem_response dem_core GTest::gtest_main)
target_compile_definitions(test_dem_layer_cli PRIVATE DEM_LAYER_EXECUTABLE="$<TARGET_FILE:dem-layer>")
add_dependencies(test_dem_layer_cli dem-layer)
gtest_discover_tests(test_dem_layer_cli TEST_PREFIX dem.cli. DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/analysis.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/analysis.cmake)
endif()
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  add_test(NAME dem.MpiEnsembleMatchesThreads
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_ensemble.sh $<TARGET_FILE:dem-layer> ${MPIEXEC_EXECUTABLE})
  set_tests_properties(dem.MpiEnsembleMatchesThreads PROPERTIES TIMEOUT 300)
endif()
# The creep verdict applied to a scan's status files (dem/scripts/critical_by_creep.py).
if(GRANULAR_PYTHON)
  add_test(NAME dem.CriticalByCreepCountsBothVerdicts
           COMMAND ${GRANULAR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_critical_by_creep.py
                   ${PROJECT_SOURCE_DIR}/dem/scripts/critical_by_creep.py)
endif()
