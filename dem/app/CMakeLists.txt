add_executable(dem-layer main.cpp)
target_link_libraries(dem-layer PRIVATE dem_response dem_analysis dem_core granular_io)
