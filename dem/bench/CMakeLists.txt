add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE dem_response dem_core granular_io)
add_executable(bench_strict bench_strict.cpp)
target_link_libraries(bench_strict PRIVATE dem_core granular_io)
