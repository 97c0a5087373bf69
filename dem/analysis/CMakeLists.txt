# dem_analysis: contact stiffness matrix, linear response, microstructure
# statistics, vibration modes (the `dem-layer micro` / `modes` subcommands are in dem/app).
# Dense eigenproblems go through LAPACKE, the C interface to LAPACK (dsyevd,
# dsyevr); on Debian liblapack.so.3 under it is an alternative that points to
# OpenBLAS when libopenblas0-pthread is installed.
find_package(LAPACK REQUIRED)
find_path(LAPACKE_INCLUDE_DIR lapacke.h REQUIRED)
find_library(LAPACKE_LIBRARY lapacke REQUIRED)
add_library(dem_analysis
  src/stiffness.cpp
  src/linear_response.cpp
  src/modes.cpp
  src/synthetic_packing.cpp
  src/micro.cpp
  src/micro_sample.cpp
  src/coarse_fields.cpp)
target_include_directories(dem_analysis PUBLIC include PRIVATE ${LAPACKE_INCLUDE_DIR})
target_link_libraries(dem_analysis PUBLIC dem_core granular_io Eigen3::Eigen
                      PRIVATE ${LAPACKE_LIBRARY} ${LAPACK_LIBRARIES})

# Benchmark (figures, not a test): bench_modes --help
add_executable(bench_modes bench/bench_modes.cpp)
target_link_libraries(bench_modes PRIVATE dem_analysis)
add_executable(bench_prestress bench/bench_prestress.cpp)
target_link_libraries(bench_prestress PRIVATE dem_analysis)
