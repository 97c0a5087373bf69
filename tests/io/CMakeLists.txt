add_executable(test_io test_profile.cpp test_kernel.cpp test_command_line.cpp test_material.cpp test_progress.cpp test_header_lines.cpp)
target_link_libraries(test_io PRIVATE fem_models GTest::gtest_main)
gtest_discover_tests(test_io TEST_PREFIX io. DISCOVERY_TIMEOUT 60)
# The version output headers name (fem/io/src/write_version.cmake): dirty for source changes, not for data/.
add_test(NAME io.VersionIsDirtyForSourceNotForData
         COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/fem/io/src/write_version.cmake
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/version_check -P ${CMAKE_CURRENT_SOURCE_DIR}/check_version.cmake)
