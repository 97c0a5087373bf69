# layer-response: standalone continuum predictions (fem, spectral, halfspace).
add_executable(layer-response src/layer_response.cpp)
target_link_libraries(layer-response PRIVATE fem_fe)
