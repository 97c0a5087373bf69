# Tests of the deal.II finite-element layer and of layer-response.
add_executable(test_fe test_fe_main.cpp test_fe_layer.cpp test_fe_graded.cpp test_layer_response.cpp)
target_link_libraries(test_fe PRIVATE fem_fe GTest::gtest)
target_compile_definitions(test_fe PRIVATE LAYER_RESPONSE="$<TARGET_FILE:layer-response>")
add_dependencies(test_fe layer-response)
gtest_discover_tests(test_fe DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)

# The same profile under mpirun -np 2 (distributed mesh, Trilinos) as in serial.
add_executable(test_fe_mpi test_fe_main.cpp test_fe_mpi.cpp)
target_link_libraries(test_fe_mpi PRIVATE fem_fe GTest::gtest)
if(MPIEXEC_EXECUTABLE)
  add_test(NAME fe_mpi_np2_equals_serial
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 2
                   $<TARGET_FILE:test_fe_mpi>)
  set_tests_properties(fe_mpi_np2_equals_serial PROPERTIES TIMEOUT 300)
endif()
