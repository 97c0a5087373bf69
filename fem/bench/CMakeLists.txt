# deal.II-free benchmark of the spectral (exact periodic layer) model.
add_executable(bench_spectral bench_spectral.cpp)
target_link_libraries(bench_spectral PRIVATE fem_models)
