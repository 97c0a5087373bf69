# granular_io: the shared contracts of fem/io/FORMATS.md (profile CSV, coarse-graining
# kernel, atomic output, CSV tables, command line, progress lines).  No deal.II, no Eigen:
# the DEM links it.
add_library(granular_io
  io/src/profile.cpp
  io/src/kernel.cpp
  io/src/field_kernel.cpp
  io/src/grid_vtu.cpp
  io/src/atomic_file.cpp
  io/src/command_line.cpp
  io/src/plot.cpp
  io/src/progress.cpp
  io/src/header_lines.cpp
  io/src/table.cpp)
target_include_directories(granular_io PUBLIC io/include)
# The version every output header names: git describe of the source tree, at configure time.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE GRANULAR_SOURCE_VERSION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE granular_git_result)
if(NOT granular_git_result EQUAL 0 OR GRANULAR_SOURCE_VERSION STREQUAL "")
  set(GRANULAR_SOURCE_VERSION unknown)
endif()
configure_file(io/src/granular_io_version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/granular_io_version.hpp" @ONLY)
target_include_directories(granular_io PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(granular_io PUBLIC Threads::Threads)
target_compile_definitions(granular_io PRIVATE
  GRANULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRANULAR_PYTHON="${GRANULAR_PYTHON}")

# fem_models: the material and the closed-form / semi-analytic layer models.
add_library(fem_models
  models/src/orthotropic.cpp
  models/src/graded_material.cpp
  models/src/layer_model.cpp
  models/src/lekhnitskii.cpp
  models/src/halfspace.cpp
  models/src/spectral_layer.cpp)
target_include_directories(fem_models PUBLIC models/include)
target_link_libraries(fem_models PUBLIC granular_io Eigen3::Eigen)

# The half-space and spectral (exact periodic layer) models are added to
# fem_models above; the deal.II finite-element layer lives in fe/ and is the
# only part of the project that includes deal.II headers.
add_subdirectory(bench)
if(GRANULAR_WITH_DEALII)
  add_subdirectory(fe)
  add_subdirectory(app)
endif()
