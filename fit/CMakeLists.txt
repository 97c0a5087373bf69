# fit: the orthotropic fit of the continuum models to response profiles.
# fit_core needs only fem_models (spectral layer) and NLopt; the deal.II FE
# model is wired in when fem_fe exists (GRANULAR_FIT_WITH_FE).
# The graded families' names and sizes (one header), for the study too.
add_library(fit_catalog INTERFACE)
target_include_directories(fit_catalog INTERFACE include)

add_library(fit_core
  src/profile_set.cpp
  src/profile_sampling.cpp
  src/admissible_coordinates.cpp
  src/misfit.cpp
  src/orthotropic_fit.cpp
  src/synthetic_profiles.cpp
  src/fit_report.cpp
  src/fit_models.cpp
  src/least_squares.cpp
  src/graded_fit.cpp
  src/measured_profile.cpp
  src/graded_report.cpp)
target_include_directories(fit_core PUBLIC include)
target_link_libraries(fit_core PUBLIC fit_catalog fem_models ${NLOPT_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json)
if(TARGET fem_fe)
  target_link_libraries(fit_core PUBLIC fem_fe)
  target_compile_definitions(fit_core PUBLIC GRANULAR_FIT_WITH_FE)
endif()

add_executable(orthofit app/orthofit.cpp)
target_link_libraries(orthofit PRIVATE fit_core)

add_executable(make-synthetic-profiles app/make_synthetic_profiles.cpp)
target_link_libraries(make-synthetic-profiles PRIVATE fit_core)

add_executable(bench_fit bench/bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE fit_core)
add_subdirectory(study)

if(TARGET fem_fe)
  add_subdirectory(crosscheck)
endif()
