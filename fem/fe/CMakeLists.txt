# fem_fe: the deal.II finite-element layer.  deal.II headers stay in src/*.cc;
# include/fem_fe/fe_layer.hpp is plain C++ (pimpl).
add_library(fem_fe src/fe_layer.cc src/fe_fields.cc src/fe_modes.cc src/base_trace.cpp)
target_include_directories(fem_fe PUBLIC include)
deal_ii_setup_target(fem_fe)
# deal_ii_setup_target uses the plain target_link_libraries signature.
target_link_libraries(fem_fe fem_models Eigen3::Eigen)

add_executable(bench_fe bench/bench_fe.cpp)
target_link_libraries(bench_fe PRIVATE fem_fe)
