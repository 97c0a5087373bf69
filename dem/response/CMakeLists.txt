# dem_response: overload response (MD and linear), profiles, ensembles, alpha_c scan.
add_library(dem_response
  src/overload.cpp
  src/profile_builder.cpp
  src/parallel.cpp
  src/ensemble.cpp
  src/critical.cpp
  src/resume.cpp
  src/load_parts.cpp
  src/jackknife.cpp)
target_include_directories(dem_response PUBLIC include)
target_link_libraries(dem_response PUBLIC dem_core dem_analysis granular_io Threads::Threads)
if(MPI_CXX_FOUND)
  target_link_libraries(dem_response PUBLIC MPI::MPI_CXX)
  target_compile_definitions(dem_response PRIVATE GRANULAR_HAVE_MPI)
endif()
