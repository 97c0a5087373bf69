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
  io/src/table.cpp
  io/src/csv_table.cpp)
target_include_directories(granular_io PUBLIC io/include)
# The version every output header names: git describe of the source tree at build time.
set(granular_version_header "${CMAKE_CURRENT_BINARY_DIR}/generated/granular_io_version.hpp")
add_custom_target(granular_io_version
  COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/io/src/granular_io_version.hpp.in
          -DOUTPUT=${granular_version_header} -P ${CMAKE_CURRENT_SOURCE_DIR}/io/src/write_version.cmake
  BYPRODUCTS "${granular_version_header}"
  COMMENT "source version (git describe)")
add_dependencies(granular_io granular_io_version)
target_include_directories(granular_io PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(granular_io PUBLIC Threads::Threads)
target_compile_definitions(granular_io PRIVATE
  GRANULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GRANULAR_PYTHON="${GRANULAR_PYTHON}")

# fem_models: the material and the closed-form / semi-analytic layer models.
add_library(fem_models
  models/src/orthotropic.cpp
  models/src/graded_material.cpp
  models/src/height_profile.cpp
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
