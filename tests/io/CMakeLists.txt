add_executable(test_io test_profile.cpp test_kernel.cpp test_command_line.cpp test_material.cpp test_progress.cpp test_header_lines.cpp)
target_link_libraries(test_io PRIVATE fem_models GTest::gtest_main)
gtest_discover_tests(test_io TEST_PREFIX io. DISCOVERY_TIMEOUT 60)
