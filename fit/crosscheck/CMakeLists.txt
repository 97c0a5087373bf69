# crosscheck: the DEM's fields inside the layer (dem-layer fields) against the
# fitted continuum (FE): E1/kn, interior stresses, vibration modes.  Needs the
# deal.II FE layer.
add_library(crosscheck_core src/field_table.cpp src/fitted_material.cpp src/comparison.cpp src/local_stiffness.cpp)
target_include_directories(crosscheck_core PUBLIC include)
target_link_libraries(crosscheck_core PUBLIC fem_fe granular_io Eigen3::Eigen)

add_executable(crosscheck app/crosscheck.cpp)
target_link_libraries(crosscheck PRIVATE crosscheck_core)

# local-stiffness: the stiffness by band of height read from the same fields.
add_executable(local-stiffness app/local_stiffness.cpp)
target_link_libraries(local-stiffness PRIVATE crosscheck_core fit_core)
